"""The validation study behind docs/validation.md: its conditions (`conditions`), the scored
coupled runs (`runs`), the document (`report`) and the command line (`cli`:
`touchdown-validation`, `scripts/validation.py`). Its figures are drawn by
touchdown.plots.validation."""
