//! Command-line arguments.

use std::path::PathBuf;

pub const USAGE: &str = "\
orbit-id: identify the orbit response of a rotor on its touchdown bearings from measured
displacements (time, x, y) and write the class timeline.

USAGE:
    orbit-id --clearance C [OPTIONS] INPUT

INPUT is a CSV (comma, semicolon or tab separated) or whitespace-separated text file, or - for
standard input. A header line is optional; lines starting with # are comments. Time is in
seconds; x is horizontal, y vertical (up), relative to the bearing centre.

OPTIONS:
    --clearance C       radial clearance of the touchdown bearing, in --units or with an
                        explicit unit: 0.25mm, 250um, 2.5e-4m (required)
    --units U           unit of x and y (and of a bare clearance): m, mm, um (or µm) [m]
    --sample-rate HZ    sample rate; default: inferred from the time column
    --time-col COL      time column, by header name or 1-based index [time or t, else 1]
    --x-col COL         x column [x, else 2]
    --y-col COL         y column [y, else 3]
    --format F          timeline format: csv or json [json if OUTPUT ends in .json, else csv]
    -o, --output PATH   write the timeline to PATH (atomically) instead of standard output;
                        the summary then goes to standard output, otherwise to standard error
    --window N          analysis window, samples [derived from clearance and sample rate]
    --hop N             samples between analyses [window/6]
    --hysteresis K      consecutive analyses a new class must win [2]
    -q, --quiet         no summary
    -h, --help          this help
    -V, --version       version
";

/// Unit of length of the displacement columns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Unit {
    M,
    Mm,
    Um,
}

impl Unit {
    pub fn parse(s: &str) -> Option<Unit> {
        match s {
            "m" => Some(Unit::M),
            "mm" => Some(Unit::Mm),
            "um" | "µm" | "μm" => Some(Unit::Um),
            _ => None,
        }
    }

    /// Metres per unit.
    pub fn metres(self) -> f64 {
        match self {
            Unit::M => 1.0,
            Unit::Mm => 1e-3,
            Unit::Um => 1e-6,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Unit::M => "m",
            Unit::Mm => "mm",
            Unit::Um => "µm",
        }
    }
}

/// A column, by header name or 1-based index.
#[derive(Debug, Clone, PartialEq)]
pub enum Column {
    Name(String),
    Index(usize),
}

impl Column {
    fn parse(s: &str) -> Column {
        match s.parse::<usize>() {
            Ok(i) if i >= 1 => Column::Index(i),
            _ => Column::Name(s.to_string()),
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Format {
    Csv,
    Json,
}

/// A clearance as given: a value and, if written with it, its unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    pub value: f64,
    pub unit: Option<Unit>,
}

impl Clearance {
    pub fn parse(s: &str) -> Result<Clearance, String> {
        let t = s.trim();
        for (suffix, unit) in [
            ("µm", Unit::Um),
            ("μm", Unit::Um),
            ("um", Unit::Um),
            ("mm", Unit::Mm),
            ("m", Unit::M),
        ] {
            if let Some(num) = t.strip_suffix(suffix)
                && let Ok(v) = num.trim().parse::<f64>()
            {
                return Clearance::checked(v, Some(unit), s);
            }
        }
        match t.parse::<f64>() {
            Ok(v) => Clearance::checked(v, None, s),
            Err(_) => Err(format!(
                "--clearance: expected a number with an optional unit (m, mm, um), got '{s}'"
            )),
        }
    }

    fn checked(value: f64, unit: Option<Unit>, raw: &str) -> Result<Clearance, String> {
        if value.is_finite() && value > 0.0 {
            Ok(Clearance { value, unit })
        } else {
            Err(format!(
                "--clearance: expected a positive finite length, got '{raw}'"
            ))
        }
    }

    /// The clearance in metres, with `default` the unit of the displacement columns.
    pub fn metres(self, default: Unit) -> f64 {
        self.value * self.unit.unwrap_or(default).metres()
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Args {
    pub input: String,
    pub clearance: Clearance,
    pub units: Unit,
    pub sample_rate: Option<f64>,
    pub time_col: Option<Column>,
    pub x_col: Option<Column>,
    pub y_col: Option<Column>,
    pub format: Format,
    pub output: Option<PathBuf>,
    pub window: Option<usize>,
    pub hop: Option<usize>,
    pub hysteresis: Option<u32>,
    pub quiet: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    Run(Box<Args>),
    Help,
    Version,
}

fn number<T: std::str::FromStr>(flag: &str, v: &str, what: &str) -> Result<T, String> {
    v.parse::<T>()
        .map_err(|_| format!("{flag}: expected {what}, got '{v}'"))
}

/// Parses the arguments after the program name.
pub fn parse(args: &[String]) -> Result<Command, String> {
    let mut input = None;
    let mut clearance = None;
    let mut units = Unit::M;
    let mut sample_rate = None;
    let (mut time_col, mut x_col, mut y_col) = (None, None, None);
    let mut format = None;
    let mut output = None;
    let (mut window, mut hop, mut hysteresis) = (None, None, None);
    let mut quiet = false;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        // --flag=value is accepted as well as --flag value.
        let (flag, inline) = match a.split_once('=') {
            Some((f, v)) if f.starts_with("--") => (f, Some(v.to_string())),
            _ => (a.as_str(), None),
        };
        let mut value = |name: &str| -> Result<String, String> {
            match &inline {
                Some(v) => Ok(v.clone()),
                None => it
                    .next()
                    .cloned()
                    .ok_or_else(|| format!("{name}: a value is missing")),
            }
        };
        match flag {
            "-h" | "--help" => return Ok(Command::Help),
            "-V" | "--version" => return Ok(Command::Version),
            "-q" | "--quiet" => quiet = true,
            "--clearance" => clearance = Some(Clearance::parse(&value(flag)?)?),
            "--units" => {
                let v = value(flag)?;
                units = Unit::parse(&v)
                    .ok_or_else(|| format!("--units: expected m, mm or um, got '{v}'"))?;
            }
            "--sample-rate" => {
                let v = value(flag)?;
                let f: f64 = number(flag, &v, "a sample rate in Hz")?;
                if !(f.is_finite() && f > 0.0) {
                    return Err(format!(
                        "--sample-rate: expected a positive rate in Hz, got '{v}'"
                    ));
                }
                sample_rate = Some(f);
            }
            "--time-col" => time_col = Some(Column::parse(&value(flag)?)),
            "--x-col" => x_col = Some(Column::parse(&value(flag)?)),
            "--y-col" => y_col = Some(Column::parse(&value(flag)?)),
            "--format" => {
                let v = value(flag)?;
                format = Some(match v.as_str() {
                    "csv" => Format::Csv,
                    "json" => Format::Json,
                    _ => return Err(format!("--format: expected csv or json, got '{v}'")),
                });
            }
            "-o" | "--output" => {
                let v = value(flag)?;
                output = if v == "-" {
                    None
                } else {
                    Some(PathBuf::from(v))
                };
            }
            "--window" => window = Some(number(flag, &value(flag)?, "a number of samples")?),
            "--hop" => hop = Some(number(flag, &value(flag)?, "a number of samples")?),
            "--hysteresis" => {
                hysteresis = Some(number(flag, &value(flag)?, "a number of analyses")?)
            }
            _ if flag.starts_with('-') && flag != "-" => {
                return Err(format!("unknown option '{a}' (see --help)"));
            }
            _ => {
                if input.is_some() {
                    return Err(format!(
                        "only one INPUT file is expected, got a second: '{a}'"
                    ));
                }
                input = Some(a.clone());
            }
        }
    }
    let input = input.ok_or("an INPUT file is missing (see --help)")?;
    let clearance = clearance.ok_or("--clearance is required, e.g. --clearance 0.25mm")?;
    let format = format.unwrap_or(match &output {
        Some(p)
            if p.extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("json")) =>
        {
            Format::Json
        }
        _ => Format::Csv,
    });
    Ok(Command::Run(Box::new(Args {
        input,
        clearance,
        units,
        sample_rate,
        time_col,
        x_col,
        y_col,
        format,
        output,
        window,
        hop,
        hysteresis,
        quiet,
    })))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(s: &str) -> Result<Args, String> {
        let v: Vec<String> = s.split_whitespace().map(String::from).collect();
        match parse(&v)? {
            Command::Run(a) => Ok(*a),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn clearance_with_and_without_units() {
        assert_eq!(Clearance::parse("0.25mm").unwrap().metres(Unit::M), 0.25e-3);
        assert_eq!(Clearance::parse("250 um").unwrap().metres(Unit::M), 250e-6);
        assert_eq!(Clearance::parse("250µm").unwrap().metres(Unit::M), 250e-6);
        assert_eq!(
            Clearance::parse("2.5e-4m").unwrap().metres(Unit::Mm),
            2.5e-4
        );
        assert_eq!(Clearance::parse("0.25").unwrap().metres(Unit::Mm), 0.25e-3);
        assert!(Clearance::parse("-1mm").unwrap_err().contains("positive"));
        assert!(Clearance::parse("abc").unwrap_err().contains("'abc'"));
        assert!(Clearance::parse("NaN").is_err());
    }

    #[test]
    fn full_command_line() {
        let a = run("--clearance 0.25mm --units um --sample-rate 10000 --time-col 1 --x-col pos_x --y-col=pos_y --hop 100 -o out.json data.txt").unwrap();
        assert_eq!(a.input, "data.txt");
        assert_eq!(a.units, Unit::Um);
        assert_eq!(a.sample_rate, Some(10000.0));
        assert_eq!(a.time_col, Some(Column::Index(1)));
        assert_eq!(a.x_col, Some(Column::Name("pos_x".into())));
        assert_eq!(a.y_col, Some(Column::Name("pos_y".into())));
        assert_eq!(a.hop, Some(100));
        assert_eq!(a.format, Format::Json, "from the output extension");
        assert_eq!(a.clearance.metres(a.units), 0.25e-3);
        let a = run("--clearance 250 --units um - --format json").unwrap();
        assert_eq!(a.input, "-");
        assert_eq!(a.output, None);
        assert_eq!(a.format, Format::Json);
        assert_eq!(run("--clearance 1mm x.csv").unwrap().format, Format::Csv);
    }

    #[test]
    fn errors_say_what_was_expected() {
        assert!(
            run("data.csv")
                .unwrap_err()
                .contains("--clearance is required")
        );
        assert!(run("--clearance 1mm").unwrap_err().contains("INPUT"));
        assert!(
            run("--clearance 1mm --units inch a")
                .unwrap_err()
                .contains("'inch'")
        );
        assert!(
            run("--clearance 1mm --format xml a")
                .unwrap_err()
                .contains("csv or json")
        );
        assert!(
            run("--clearance 1mm --sample-rate -5 a")
                .unwrap_err()
                .contains("positive")
        );
        assert!(
            run("--clearance 1mm --hop x a")
                .unwrap_err()
                .contains("'x'")
        );
        assert!(
            run("--clearance 1mm --bogus a")
                .unwrap_err()
                .contains("--bogus")
        );
        assert!(run("--clearance 1mm a b").unwrap_err().contains("'b'"));
        assert!(run("a --clearance").unwrap_err().contains("missing"));
        assert_eq!(parse(&["-h".to_string()]).unwrap(), Command::Help);
        assert_eq!(parse(&["--version".to_string()]).unwrap(), Command::Version);
    }
}
