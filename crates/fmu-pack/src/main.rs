//! `fmu-pack`: builds a `.fmu` archive (FMI 2.0) from a model description, a shared library
//! and a Markdown page of documentation.
//!
//! ```text
//! fmu-pack --xml modelDescription.xml --lib target/release/liborbit_identifier.so \
//!          --doc documentation.md --out target/fmu/OrbitIdentifier.fmu
//! ```
//! The archive holds `modelDescription.xml`, `binaries/linux64/<modelIdentifier>.so` and
//! `documentation/index.html` (the Markdown page followed by a table of every variable,
//! generated from the XML), deflate-compressed, with forward-slash names. It is written to a
//! temporary file and renamed, so an interrupted run never leaves a partial `.fmu`.
#![forbid(unsafe_code)]

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use fmu_codegen::{Checked, Kind};

struct Args {
    xml: PathBuf,
    lib: PathBuf,
    doc: PathBuf,
    out: PathBuf,
}

const USAGE: &str = "usage: fmu-pack --xml modelDescription.xml --lib lib<name>.so --doc documentation.md --out <Model>.fmu";

fn args() -> Result<Args, String> {
    let mut xml = None;
    let mut lib = None;
    let mut doc = None;
    let mut out = None;
    let mut it = std::env::args_os().skip(1);
    while let Some(flag) = it.next() {
        let slot = match flag.to_str() {
            Some("--xml") => &mut xml,
            Some("--lib") => &mut lib,
            Some("--doc") => &mut doc,
            Some("--out") => &mut out,
            Some("-h" | "--help") => return Err(USAGE.into()),
            _ => return Err(format!("unknown argument {flag:?}\n{USAGE}")),
        };
        *slot = Some(PathBuf::from(
            it.next()
                .ok_or_else(|| format!("{flag:?} needs a value\n{USAGE}"))?,
        ));
    }
    let need = |v: Option<PathBuf>, name: &str| v.ok_or_else(|| format!("missing {name}\n{USAGE}"));
    Ok(Args {
        xml: need(xml, "--xml")?,
        lib: need(lib, "--lib")?,
        doc: need(doc, "--doc")?,
        out: need(out, "--out")?,
    })
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn variable_table(checked: &Checked) -> String {
    let mut html = String::new();
    for (title, causalities) in [
        ("Inputs", &["input"][..]),
        ("Outputs", &["output"][..]),
        ("Parameters", &["parameter", "calculatedParameter"][..]),
    ] {
        let vars: Vec<_> = checked
            .variables
            .iter()
            .filter(|v| causalities.contains(&v.causality.as_str()))
            .collect();
        if vars.is_empty() {
            continue;
        }
        html.push_str(&format!("<h2>{title}</h2>\n<table>\n<tr><th>name</th><th>type</th><th>unit</th><th>start</th><th>range</th><th>variability</th><th>value reference</th><th>description</th></tr>\n"));
        for v in vars {
            let ty = match v.kind {
                Kind::Real => "Real",
                Kind::Integer => "Integer",
                Kind::Boolean => "Boolean",
                Kind::String => "String",
            };
            let range = match (v.min, v.max) {
                (None, None) => String::new(),
                (a, b) => format!(
                    "[{}, {}]",
                    a.map_or("−∞".into(), |x| x.to_string()),
                    b.map_or("∞".into(), |x| x.to_string())
                ),
            };
            html.push_str(&format!(
                "<tr><td><code>{}</code></td><td>{ty}</td><td>{}</td><td>{}</td><td>{range}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                escape(&v.name),
                escape(v.unit.as_deref().unwrap_or("")),
                escape(v.start.as_deref().unwrap_or("")),
                escape(&v.variability),
                v.value_reference,
                escape(&v.description)
            ));
        }
        html.push_str("</table>\n");
    }
    html
}

fn documentation(checked: &Checked, markdown: &str) -> String {
    let md = &checked.md;
    let mut body = String::new();
    pulldown_cmark::html::push_html(
        &mut body,
        pulldown_cmark::Parser::new_ext(markdown, pulldown_cmark::Options::ENABLE_TABLES),
    );
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{name}</title>\n<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto;line-height:1.4}}table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;padding:.2em .5em;vertical-align:top}}code{{background:#f3f3f3}}</style>\n</head>\n<body>\n<p><small>{name} {version} · FMI 2.0 Co-Simulation · GUID <code>{guid}</code></small></p>\n{body}\n<h1>Variables</h1>\n<p>Generated from <code>modelDescription.xml</code>.</p>\n{table}</body>\n</html>\n",
        name = escape(&md.model_name),
        version = escape(&md.version),
        guid = escape(&md.guid),
        table = variable_table(checked)
    )
}

fn pack(a: &Args) -> Result<(), String> {
    let xml = std::fs::read_to_string(&a.xml)
        .map_err(|e| format!("cannot read {}: {e}", a.xml.display()))?;
    let checked = fmu_codegen::check(fmu_codegen::parse(&xml)?)?;
    let lib = std::fs::read(&a.lib).map_err(|e| format!("cannot read {}: {e}", a.lib.display()))?;
    if !lib.starts_with(b"\x7fELF") {
        return Err(format!("{} is not an ELF shared library", a.lib.display()));
    }
    let markdown = std::fs::read_to_string(&a.doc)
        .map_err(|e| format!("cannot read {}: {e}", a.doc.display()))?;
    let html = documentation(&checked, &markdown);

    if let Some(dir) = a.out.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    let tmp = a.out.with_extension("fmu.partial");
    let file =
        std::fs::File::create(&tmp).map_err(|e| format!("cannot create {}: {e}", tmp.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    let lib_name = format!("binaries/linux64/{}.so", checked.model_identifier);
    let entries: [(&str, &[u8]); 3] = [
        ("modelDescription.xml", xml.as_bytes()),
        (&lib_name, &lib),
        ("documentation/index.html", html.as_bytes()),
    ];
    let write = |zip: &mut zip::ZipWriter<std::fs::File>| -> Result<(), zip::result::ZipError> {
        for (name, data) in entries {
            let o = if name.ends_with(".so") {
                opts.unix_permissions(0o755)
            } else {
                opts
            };
            zip.start_file(name, o)?;
            zip.write_all(data)?;
        }
        Ok(())
    };
    write(&mut zip).map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
    zip.finish()
        .map_err(|e| format!("cannot finish {}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, &a.out)
        .map_err(|e| format!("cannot rename to {}: {e}", a.out.display()))?;
    Ok(())
}

fn main() -> ExitCode {
    let result = args().and_then(|a| {
        pack(&a)?;
        println!("{}", a.out.display());
        Ok::<_, String>(())
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-pack: {e}");
            ExitCode::FAILURE
        }
    }
}
