//! Scores the orbit identifier on the orbit corpus (`orbit-corpus`): every record is measured
//! through an installation (`orbit_corpus::measure`: clearance parameter, sensor zero, gains,
//! runout, white noise), pushed sample by sample into an [`orbit_id::Detector`], and the class
//! it reports after each sample compared with the record's truth, which its generator decided
//! from its own physics.
//!
//! Four rules are scored on the same samples: the identifier as shipped
//! ([`Rule::Identifier`]), the same with its bore estimator off ([`Rule::EstimatorOff`]) or
//! with its short analyses off ([`Rule::SingleWindow`], the class of the analysis window
//! alone), and the source paper's rule alone ([`Rule::Paper`], the detector's `paper_class`).
//!
//! Besides the accuracy, each rule's latency on every established response of the truth
//! (`orbit_class::score::held_latencies`: from the start of the response to the first sample
//! after which the class equals it for [`HOLD`]), and the identifier's `touchdown` against the
//! generator's first contact.
//!
//! Which samples count is the definition of docs/validation.md (`orbit_class::score`): after
//! the first analysis window, and away from every change of the truth — from the truth's own
//! lag before it to one analysis window after it.

#![forbid(unsafe_code)]

use orbit_class::OrbitClass;
use orbit_class::score;
use orbit_corpus::{Family, Installation, Record};
use orbit_id::{Detector, Settings};
use serde::Serialize;

/// A decision rule scored on the corpus.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Rule {
    /// The identifier as shipped (`orbit_class`).
    Identifier,
    /// The identifier with `bore_estimation = false`: every cue against the clearance
    /// parameter about the sensor zero.
    EstimatorOff,
    /// The identifier with `early_decision = false`: the class of the analysis window alone,
    /// one window and the debounce after a change.
    SingleWindow,
    /// The source paper's rule alone on the identifier's window (`paper_class`).
    Paper,
}

/// How long a class must stay right for a response to count as found, s.
pub const HOLD: f64 = 0.05;

impl Rule {
    /// Every rule, in the order of the tables.
    pub const ALL: [Rule; 4] = [
        Rule::Identifier,
        Rule::EstimatorOff,
        Rule::SingleWindow,
        Rule::Paper,
    ];

    /// Short name for tables.
    pub fn name(self) -> &'static str {
        match self {
            Rule::Identifier => "identifier",
            Rule::EstimatorOff => "estimator off",
            Rule::SingleWindow => "single window",
            Rule::Paper => "paper",
        }
    }
}

/// Counted and right samples per truth class (index = class code 0..3).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Tally {
    pub counted: [u64; 4],
    pub right: [u64; 4],
}

impl Tally {
    /// Adds another tally.
    pub fn add(&mut self, other: &Tally) {
        for k in 0..4 {
            self.counted[k] += other.counted[k];
            self.right[k] += other.right[k];
        }
    }

    /// Accuracy on the samples whose truth is `class`; None when none counted.
    pub fn class_accuracy(&self, class: OrbitClass) -> Option<f64> {
        let k = class.code() as usize;
        (self.counted[k] > 0).then(|| self.right[k] as f64 / self.counted[k] as f64)
    }

    /// Accuracy over every counted sample; None when none counted.
    pub fn accuracy(&self) -> Option<f64> {
        let n: u64 = self.counted.iter().sum();
        let r: u64 = self.right.iter().sum();
        (n > 0).then(|| r as f64 / n as f64)
    }

    /// The tally of one class series against the truth over the counted samples.
    pub fn of(truth: &[OrbitClass], class: &[OrbitClass], counted: &[bool]) -> Tally {
        let mut t = Tally::default();
        for ((&tr, &cl), &keep) in truth.iter().zip(class).zip(counted) {
            if keep {
                let k = tr.code() as usize;
                t.counted[k] += 1;
                t.right[k] += u64::from(tr == cl);
            }
        }
        t
    }
}

/// The conditions a record is measured under: an installation and a noise level.
#[derive(Debug, Clone, Copy)]
pub struct Condition {
    /// Name of the installation (`Installation::extremes`).
    pub installation_name: &'static str,
    pub installation: Installation,
    /// SNR, dB (relative to c²/2 per axis); None: noise-free.
    pub snr_db: Option<f64>,
}

impl Condition {
    /// The noise level as table text.
    pub fn noise_name(&self) -> String {
        match self.snr_db {
            None => "noise-free".into(),
            Some(s) => format!("{s:.0} dB"),
        }
    }
}

/// How one rule scored on a record.
#[derive(Debug, Clone)]
pub struct RuleScore {
    pub rule: Rule,
    pub tally: Tally,
    /// The latency of every established response, s (None: never found).
    pub latencies: Vec<Option<f64>>,
    /// Flicker on steady responses: changes of the reported class between consecutive counted
    /// samples, and the counted time, s.
    pub changes: u64,
    pub steady: f64,
}

/// Changes of `class` between consecutive samples that both count, and the counted time at
/// `sample_rate`.
pub fn flicker(class: &[OrbitClass], counted: &[bool], sample_rate: f64) -> (u64, f64) {
    let changes = (1..class.len())
        .filter(|&k| counted[k] && counted[k - 1] && class[k] != class[k - 1])
        .count() as u64;
    let n = counted.iter().filter(|&&c| c).count();
    (changes, n as f64 / sample_rate)
}

/// One record under one condition.
#[derive(Debug, Clone)]
pub struct RecordScore {
    pub family: Family,
    pub kind: &'static str,
    pub seed: u64,
    pub params: Vec<(&'static str, f64)>,
    pub clearance: f64,
    pub rules: Vec<RuleScore>,
    /// The identifier's `touchdown` against the generator's contact: the time from the first
    /// contact to the first `touchdown`, s (None when either never happens), and whether it
    /// rose on a record that never touches.
    pub touchdown_delay: Option<f64>,
    pub false_touchdown: bool,
}

impl RecordScore {
    /// The score of `rule`, if it was run.
    pub fn rule(&self, rule: Rule) -> Option<&RuleScore> {
        self.rules.iter().find(|r| r.rule == rule)
    }
}

/// The identifier's settings for a record: derived from the clearance parameter it is given
/// and the record's sample rate.
pub fn settings(clearance: f64, sample_rate: f64, bore_estimation: bool) -> Settings {
    let mut s = Settings::derived(clearance, sample_rate);
    s.bore_estimation = bore_estimation;
    s
}

/// The settings a rule runs with for a record.
pub fn rule_settings(rule: Rule, clearance: f64, sample_rate: f64) -> Settings {
    let mut s = settings(clearance, sample_rate, rule != Rule::EstimatorOff);
    s.early_decision = rule != Rule::SingleWindow;
    s
}

/// What a detector reported after each sample of a record.
#[derive(Debug, Clone, Default)]
pub struct Run {
    pub class: Vec<OrbitClass>,
    pub paper: Vec<OrbitClass>,
    pub touchdown: Vec<bool>,
}

/// Runs a detector over the measured signals.
pub fn run(x: &[f64], y: &[f64], settings: Settings) -> Run {
    let mut det = Detector::new(settings).expect("derived settings are valid");
    let mut out = Run {
        class: Vec::with_capacity(x.len()),
        paper: Vec::with_capacity(x.len()),
        touchdown: Vec::with_capacity(x.len()),
    };
    for (&a, &b) in x.iter().zip(y) {
        det.push(a, b);
        let d = det.decision();
        out.class.push(d.class);
        out.paper.push(d.paper_class);
        out.touchdown.push(d.touchdown);
    }
    out
}

/// The time of sample `k`'s report, s: after sample `k`, at `(k + 1)/f_s`.
pub fn report_times(rec: &Record) -> Vec<f64> {
    (1..=rec.len())
        .map(|k| k as f64 / rec.sample_rate)
        .collect()
}

/// The latency of every established response of the record's truth for a class series
/// reported at `time` ([`report_times`]; `orbit_class::score::held_latencies` with [`HOLD`]).
pub fn latencies(rec: &Record, time: &[f64], class: &[OrbitClass]) -> Vec<Option<f64>> {
    score::held_latencies(time, &rec.truth, class, HOLD)
        .into_iter()
        .map(|r| r.latency)
        .collect()
}

/// How late the record's truth changes after the motion does, s: the impact model decides it
/// over a trailing window (`orbit_corpus::truth_window`), the plant over its truth window of
/// 0.1 s, while the kinematic truth changes on time. Taken as the larger of the two windows
/// for every family.
pub fn truth_lag(rec: &Record) -> f64 {
    orbit_corpus::truth_window(rec.clearance, rec.spin_frequency).max(PLANT_TRUTH_WINDOW)
}

/// The plant's default truth window, s (RotorTdb's `truth_window`).
const PLANT_TRUTH_WINDOW: f64 = 0.1;

/// The samples of a record that count in the accuracy, for an identifier whose analysis
/// window is `window` s: the class reported after sample `k` is taken at time `(k + 1)/f_s`,
/// counted after the first window and away from every change of the truth (from the truth's
/// lag before it to one window after it).
pub fn counted(rec: &Record, window: f64) -> Vec<bool> {
    score::away_from_changes(
        &report_times(rec),
        &rec.truth,
        window,
        truth_lag(rec),
        window,
    )
}

/// Scores one record under one condition for the given rules.
pub fn score_record(
    rec: &Record,
    cond: &Condition,
    noise_seed: u64,
    rules: &[Rule],
) -> RecordScore {
    let (x, y, clearance) = orbit_corpus::measure(rec, &cond.installation, cond.snr_db, noise_seed);
    let fs = rec.sample_rate;
    // Estimator on and off share the window: it follows from the clearance and the rate.
    let counted = counted(rec, settings(clearance, fs, true).window_len as f64 / fs);
    let mut out = Vec::with_capacity(rules.len());
    let time = report_times(rec);
    let mut full: Option<Run> = None;
    for &rule in rules {
        let series = match rule {
            Rule::Identifier | Rule::Paper => {
                let s = rule_settings(Rule::Identifier, clearance, fs);
                let r = full.get_or_insert_with(|| run(&x, &y, s));
                if rule == Rule::Paper {
                    r.paper.clone()
                } else {
                    r.class.clone()
                }
            }
            Rule::EstimatorOff | Rule::SingleWindow => {
                run(&x, &y, rule_settings(rule, clearance, fs)).class
            }
        };
        let (changes, steady) = flicker(&series, &counted, fs);
        out.push(RuleScore {
            rule,
            tally: Tally::of(&rec.truth, &series, &counted),
            latencies: latencies(rec, &time, &series),
            changes,
            steady,
        });
    }
    let touchdown = full.map(|r| r.touchdown).unwrap_or_default();
    let first = |v: &[bool]| v.iter().position(|&b| b);
    let contact = first(&rec.in_contact);
    let raised = first(&touchdown);
    RecordScore {
        family: rec.family,
        kind: rec.kind,
        seed: rec.seed,
        params: rec.params.clone(),
        clearance: rec.clearance,
        rules: out,
        touchdown_delay: contact.zip(raised).map(|(c, t)| (t as f64 - c as f64) / fs),
        false_touchdown: contact.is_none() && raised.is_some(),
    }
}

/// The conditions of the corpus study: every installation of `Installation::extremes` at
/// every noise level of `noise`.
pub fn conditions(noise: &[Option<f64>]) -> Vec<Condition> {
    let mut out = Vec::new();
    for (name, inst) in Installation::extremes() {
        for &snr in noise {
            out.push(Condition {
                installation_name: name,
                installation: inst,
                snr_db: snr,
            });
        }
    }
    out
}

/// Scores every record under every condition on `threads` threads; the result is in the
/// order of `conditions` × `records`.
pub fn score_all(
    records: &[Record],
    conditions: &[Condition],
    rules: &[Rule],
    threads: usize,
) -> Vec<Vec<RecordScore>> {
    let jobs: Vec<(usize, usize)> = (0..conditions.len())
        .flat_map(|c| (0..records.len()).map(move |r| (c, r)))
        .collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(vec![None; jobs.len()]);
    std::thread::scope(|s| {
        for _ in 0..threads.max(1) {
            s.spawn(|| {
                loop {
                    let j = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(&(c, r)) = jobs.get(j) else { break };
                    let seed = 0x5eed_0000 + (c as u64) * 7919 + r as u64;
                    let sc = score_record(&records[r], &conditions[c], seed, rules);
                    results.lock().unwrap()[j] = Some(sc);
                }
            });
        }
    });
    let flat: Vec<RecordScore> = results
        .into_inner()
        .unwrap()
        .into_iter()
        .map(|r| r.expect("every job ran"))
        .collect();
    flat.chunks(records.len().max(1))
        .map(|c| c.to_vec())
        .collect()
}

/// The sum of the tallies of `rule` over some record scores.
pub fn total(scores: &[RecordScore], rule: Rule) -> Tally {
    let mut t = Tally::default();
    for s in scores {
        if let Some(r) = s.rule(rule) {
            t.add(&r.tally);
        }
    }
    t
}
