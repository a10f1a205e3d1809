//! Reading time, x, y columns from delimited text, with errors that name the line.

use crate::args::Column;

/// The three columns, as read (time in s, x and y in the file's unit), with the line number
/// of each row.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    pub t: Vec<f64>,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub lines: Vec<usize>,
    /// Column names used, for messages.
    pub names: [String; 3],
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Delim {
    Char(char),
    Whitespace,
}

fn split(line: &str, d: Delim) -> Vec<&str> {
    match d {
        Delim::Char(c) => line.split(c).map(str::trim).collect(),
        Delim::Whitespace => line.split_whitespace().collect(),
    }
}

fn detect(line: &str) -> Delim {
    for c in [',', ';', '\t'] {
        if line.contains(c) {
            return Delim::Char(c);
        }
    }
    Delim::Whitespace
}

/// Reads the table. Columns default to the header names `time`/`t`, `x`, `y`
/// (case-insensitive) when there is a header, else to fields 1, 2, 3.
pub fn read(
    text: &str,
    time: Option<&Column>,
    x: Option<&Column>,
    y: Option<&Column>,
) -> Result<Table, String> {
    let mut rows = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((first_no, first)) = rows.next() else {
        return Err("the input has no data lines".into());
    };
    let delim = detect(first);
    let first_fields = split(first, delim);
    let has_header = first_fields.iter().any(|f| f.parse::<f64>().is_err());
    let header: Vec<String> = if has_header {
        first_fields
            .iter()
            .map(|f| f.trim_matches('"').to_string())
            .collect()
    } else {
        Vec::new()
    };

    let resolve = |col: Option<&Column>, defaults: &[&str], index: usize, role: &str| {
        let find = |name: &str| header.iter().position(|h| h.eq_ignore_ascii_case(name));
        match col {
            Some(Column::Index(i)) => {
                let name = header.get(i - 1).cloned().unwrap_or_else(|| format!("#{i}"));
                Ok((i - 1, name))
            }
            Some(Column::Name(n)) => {
                if !has_header {
                    return Err(format!(
                        "the {role} column was selected by name '{n}', but the input has no header line (line {first_no} is numeric); select it by number instead"
                    ));
                }
                find(n).map(|i| (i, header[i].clone())).ok_or_else(|| {
                    format!(
                        "line {first_no}: no column named '{n}' for {role} in the header (columns: {})",
                        header.join(", ")
                    )
                })
            }
            None if has_header => defaults
                .iter()
                .find_map(|d| find(d))
                .map(|i| (i, header[i].clone()))
                .ok_or_else(|| {
                    format!(
                        "line {first_no}: no {role} column ('{}') in the header (columns: {}); choose one with --{role}-col",
                        defaults.join("' or '"),
                        header.join(", "),
                    )
                }),
            None => Ok((index, format!("#{}", index + 1))),
        }
    };
    let (ti, tn) = resolve(time, &["time", "t", "time_s", "t_s"], 0, "time")?;
    let (xi, xn) = resolve(x, &["x", "x_m", "x_mm", "x_um"], 1, "x")?;
    let (yi, yn) = resolve(y, &["y", "y_m", "y_mm", "y_um"], 2, "y")?;

    let mut table = Table {
        names: [tn, xn, yn],
        ..Table::default()
    };
    let data: Box<dyn Iterator<Item = (usize, &str)>> = if has_header {
        Box::new(rows)
    } else {
        Box::new(std::iter::once((first_no, first)).chain(rows))
    };
    for (no, line) in data {
        let fields = split(line, delim);
        let get = |i: usize, name: &str| -> Result<f64, String> {
            let cell = fields.get(i).ok_or_else(|| {
                format!(
                    "line {no}: column '{name}' (field {}) is missing: the line has {} field(s)",
                    i + 1,
                    fields.len()
                )
            })?;
            let v: f64 = cell
                .trim_matches('"')
                .parse()
                .map_err(|_| format!("line {no}: column '{name}': '{cell}' is not a number"))?;
            if !v.is_finite() {
                return Err(format!(
                    "line {no}: column '{name}': {cell} is not allowed (remove or interpolate non-finite samples)"
                ));
            }
            Ok(v)
        };
        let t = get(ti, &table.names[0].clone())?;
        let xv = get(xi, &table.names[1].clone())?;
        let yv = get(yi, &table.names[2].clone())?;
        // Values are finite here, so `<=` is the negation of "increases".
        if let (Some(&prev), Some(&prev_no)) = (table.t.last(), table.lines.last())
            && t <= prev
        {
            return Err(format!(
                "line {no}: time {t} s is not after {prev} s on line {prev_no}: time must increase"
            ));
        }
        table.t.push(t);
        table.x.push(xv);
        table.y.push(yv);
        table.lines.push(no);
    }
    if table.t.len() < 2 {
        return Err(format!(
            "the input has {} data line(s); at least 2 are needed",
            table.t.len()
        ));
    }
    Ok(table)
}

/// What the time column says about the sampling.
#[derive(Debug, Clone, PartialEq)]
pub struct Sampling {
    /// Mean rate (n − 1)/(t_last − t_first), Hz.
    pub rate: f64,
    pub dt_min: f64,
    pub dt_max: f64,
    /// Largest |dt − mean dt|/mean dt.
    pub max_deviation: f64,
    /// Line of the step with the largest deviation.
    pub worst_line: usize,
}

/// Relative deviation of a step from the mean step above which sampling is not uniform.
pub const UNIFORM_TOLERANCE: f64 = 0.01;

impl Sampling {
    pub fn of(table: &Table) -> Sampling {
        let n = table.t.len();
        let mean = (table.t[n - 1] - table.t[0]) / (n - 1) as f64;
        let mut s = Sampling {
            rate: 1.0 / mean,
            dt_min: f64::INFINITY,
            dt_max: 0.0,
            max_deviation: 0.0,
            worst_line: table.lines[0],
        };
        for i in 1..n {
            let dt = table.t[i] - table.t[i - 1];
            s.dt_min = s.dt_min.min(dt);
            s.dt_max = s.dt_max.max(dt);
            let dev = (dt - mean).abs() / mean;
            if dev > s.max_deviation {
                s.max_deviation = dev;
                s.worst_line = table.lines[i];
            }
        }
        s
    }

    pub fn uniform(&self) -> bool {
        self.max_deviation <= UNIFORM_TOLERANCE
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok(text: &str) -> Table {
        read(text, None, None, None).unwrap()
    }

    fn err(text: &str) -> String {
        read(text, None, None, None).unwrap_err()
    }

    #[test]
    fn csv_with_header_and_comments() {
        let t = ok("# rig run 7\ntime,x,y\n0,1,2\n0.001, 3 ,4\n\n0.002,5,6\n");
        assert_eq!(t.t, vec![0.0, 0.001, 0.002]);
        assert_eq!(t.x, vec![1.0, 3.0, 5.0]);
        assert_eq!(t.y, vec![2.0, 4.0, 6.0]);
        assert_eq!(t.lines, vec![3, 4, 6]);
    }

    #[test]
    fn whitespace_without_header_and_other_orders() {
        let t = ok("0 1 2\n0.5\t3   4\n");
        assert_eq!(t.x, vec![1.0, 3.0]);
        let t = ok("y;T;x\n2;0;1\n4;1;3\n");
        assert_eq!(t.t, vec![0.0, 1.0]);
        assert_eq!(t.y, vec![2.0, 4.0]);
        let sel = |s: &str| Column::Name(s.into());
        let t = read(
            "s,a,b\n0,1,2\n1,3,4\n",
            Some(&sel("s")),
            Some(&sel("b")),
            Some(&Column::Index(2)),
        )
        .unwrap();
        assert_eq!(t.x, vec![2.0, 4.0]);
        assert_eq!(t.y, vec![1.0, 3.0]);
    }

    #[test]
    fn errors_name_the_line() {
        assert!(
            err("time,x\n0,1\n").contains("no y column"),
            "{}",
            err("time,x\n0,1\n")
        );
        let e = err("time,x,y\n0,1,2\n1,2\n");
        assert!(
            e.contains("line 3") && e.contains("'y'") && e.contains("2 field"),
            "{e}"
        );
        let e = err("time,x,y\n0,1,2\n1,abc,2\n");
        assert!(
            e.contains("line 3") && e.contains("'abc' is not a number"),
            "{e}"
        );
        let e = err("0 1 2\n1 NaN 2\n");
        assert!(e.contains("line 2") && e.contains("NaN"), "{e}");
        let e = err("0 1 2\n1 1 2\n1 1 2\n");
        assert!(e.contains("line 3") && e.contains("must increase"), "{e}");
        let e = err("0 1 2\n2 1 2\n1 1 2\n");
        assert!(e.contains("line 3") && e.contains("line 2"), "{e}");
        let e = read(
            "0 1 2\n1 1 2\n",
            Some(&Column::Name("t".into())),
            None,
            None,
        )
        .unwrap_err();
        assert!(e.contains("no header"), "{e}");
        let e = read(
            "a,b,c\n0,1,2\n",
            Some(&Column::Name("zz".into())),
            None,
            None,
        )
        .unwrap_err();
        assert!(e.contains("'zz'") && e.contains("a, b, c"), "{e}");
        assert!(err("# only a comment\n").contains("no data"));
        assert!(err("t,x,y\n0,1,2\n").contains("at least 2"));
    }

    #[test]
    fn sampling_is_checked() {
        let t = ok("0 0 0\n0.1 0 0\n0.2 0 0\n0.3 0 0\n");
        let s = Sampling::of(&t);
        assert!((s.rate - 10.0).abs() < 1e-9 && s.uniform());
        let t = ok("0 0 0\n0.1 0 0\n0.25 0 0\n0.3 0 0\n");
        let s = Sampling::of(&t);
        assert!(!s.uniform());
        assert_eq!(s.worst_line, 3);
    }
}
