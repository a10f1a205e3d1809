"""Builds an SSP (System Structure and Parameterization, SSP 1.0) of the coupled system
RotorTdb -> OrbitIdentifier for a reference scenario, and runs it with fmpy.ssp.

    scripts/build_ssp.py --scenario pendulum_reference            # writes target/ssp/pendulum_reference.ssp
    scripts/build_ssp.py --scenario pendulum_reference --simulate # and runs it with fmpy.ssp.simulate_ssp

The archive holds SystemStructure.ssd and both FMUs under resources/. The SSD declares the two
components, their connectors (plant x, y, orbit_truth; identifier x, y and its outputs), the
connections plant.x -> identifier.x and plant.y -> identifier.y, a parameter binding per
component with the scenario's start values (inline ssv:ParameterSet), and a default experiment.
"""
from __future__ import annotations

import argparse
import sys
import zipfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

from . import fmu, scoring
from .paths import FMU_DIR, IDENTIFIER_FMU, PLANT_FMU, ROOT
from .scenarios import load_scenario

PLANT_CONNECTORS = [("x", "output", "Real"), ("y", "output", "Real"), ("orbit_truth", "output", "Integer")]
ID_CONNECTORS = [
    ("x", "input", "Real"), ("y", "input", "Real"), ("orbit_class", "output", "Integer"),
    ("mean_radius_ratio", "output", "Real"), ("dominant_frequency", "output", "Real"),
    ("whirl_frequency", "output", "Real"), ("confidence", "output", "Real"),
]


def _types(path: Path) -> dict[str, str]:
    return {name: v.type for name, v in fmu.variables(path).items()}


def _connectors(items) -> str:
    return "\n".join(
        f'          <ssd:Connector name="{n}" kind="{k}"><ssc:{t}/></ssd:Connector>' for n, k, t in items
    )


def _parameter_set(name: str, values: dict, types: dict[str, str]) -> str:
    rows = []
    for k, v in values.items():
        t = types.get(k)
        if t is None:
            raise SystemExit(f"build_ssp: {k!r} is not a variable of {name}")
        if t == "Boolean":
            text = "true" if v else "false"
        elif t == "Integer":
            text = str(int(v))
        else:
            text = repr(float(v))
        rows.append(f'              <ssv:Parameter name={quoteattr(k)}><ssv:{t} value="{text}"/></ssv:Parameter>')
    body = "\n".join(rows)
    return f"""        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
            <ssv:ParameterSet version="1.0" name="{name}">
            <ssv:Parameters>
{body}
            </ssv:Parameters>
            </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>"""


def _component(name: str, fmu: Path, connectors, values: dict) -> str:
    """An SSD component: the FMU under resources/, its connectors and its parameter values."""
    return f"""      <ssd:Component name="{name}" type="application/x-fmu-sharedlibrary" source="resources/{fmu.name}">
        <ssd:Connectors>
{_connectors(connectors)}
        </ssd:Connectors>
{_parameter_set(name, values, _types(fmu))}
      </ssd:Component>"""


def build(scenario: str, out: Path, step: float = 1e-4) -> Path:
    values, entry = load_scenario(scenario)
    plant_fmu = FMU_DIR / PLANT_FMU
    id_fmu = FMU_DIR / IDENTIFIER_FMU
    id_values = {"clearance": entry["identifier_clearance"], "sample_rate": 1.0 / step}
    ssd = f"""<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="touchdown_{scenario}"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
  <ssd:System name="touchdown" description={quoteattr(entry["description"])}>
    <ssd:Elements>
{_component("plant", plant_fmu, PLANT_CONNECTORS, values)}
{_component("identifier", id_fmu, ID_CONNECTORS, id_values)}
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="plant" startConnector="x" endElement="identifier" endConnector="x"/>
      <ssd:Connection startElement="plant" startConnector="y" endElement="identifier" endConnector="y"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="{entry['stop_time']}"/>
</ssd:SystemStructureDescription>
"""
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".ssp.partial")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", ssd)
        z.write(plant_fmu, "resources/RotorTdb.fmu")
        z.write(id_fmu, "resources/OrbitIdentifier.fmu")
    tmp.replace(out)
    return out


def parameter_set(ssp: Path):
    """The parameters of every component's binding, as one fmpy ParameterSet with
    `component.variable` names and typed values (fmpy.ssp applies them by prefix)."""
    from fmpy.ssp.ssd import ParameterSet, find_components, read_ssd

    ssd = read_ssd(str(ssp))
    merged = ParameterSet(name="touchdown")
    for c in find_components(ssd.system):
        for binding in c.parameterBindings:
            for ps in binding.parameterValues:
                for p in ps.parameters:
                    p.name = f"{c.name}.{p.name}"
                    # fmpy sets Booleans with `value != 0.0`: give it a real bool, not "false".
                    if p.type == "Boolean":
                        p.value = p.value == "true"
                    merged.parameters.append(p)
    return merged


def simulate(ssp: Path, stop_time: float, step: float = 1e-4):
    """Runs the SSP with fmpy's fixed-step master; returns its structured result array."""
    from fmpy.ssp.simulation import simulate_ssp

    return simulate_ssp(str(ssp), stop_time=stop_time, step_size=step, parameter_set=parameter_set(ssp))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scenario", default="pendulum_reference")
    p.add_argument("--out", type=Path, help="SSP file (default target/ssp/<scenario>.ssp)")
    p.add_argument("--simulate", action="store_true", help="run it with fmpy.ssp.simulate_ssp and print a summary")
    p.add_argument("--stop-time", type=float)
    a = p.parse_args(argv)
    out = a.out or ROOT / "target" / "ssp" / f"{a.scenario}.ssp"
    build(a.scenario, out)
    print(f"wrote {out}")
    if a.simulate:
        _, entry = load_scenario(a.scenario)
        stop = a.stop_time or entry["stop_time"]
        r = simulate(out, stop)
        t = r["time"] + 1e-4  # each row holds the outputs at the end of its step
        acc = scoring.accuracy(r["identifier.orbit_class"], r["plant.orbit_truth"], scoring.after(t, 0.2))
        print(f"simulated {stop:g} s with fmpy.ssp: agreement with orbit_truth after 0.2 s {100 * acc:.1f} %")
    return 0


if __name__ == "__main__":
    sys.exit(main())
