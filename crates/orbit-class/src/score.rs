//! Scores of an identified class sequence against the plant's `orbit_truth`, sample by sample,
//! with the definitions of docs/validation.md:
//!
//! - *truth stretches*: the runs of constant truth ([`stretches`]);
//! - *accuracy*: the share of the counted samples where the identified class equals the truth
//!   ([`accuracy`]), counted after a warm-up ([`after_warmup`]) and, for the validation's figure,
//!   also away from every change of the truth ([`away_from_changes`]);
//! - *latency* of every established response ([`latencies`]).
//!
//! A sequence is given as parallel slices: the time of each sample \[s\], the truth and the
//! identified class. Every function panics when the slices differ in length (a caller's bug).

use core::ops::Range;

use crate::OrbitClass;

/// The stretches of constant truth, in order: index ranges that cover `truth`, each starting
/// where the truth changes (the first one at 0). Empty for an empty sequence.
pub fn stretches<C: PartialEq>(truth: &[C]) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    for i in 1..truth.len() {
        if truth[i] != truth[i - 1] {
            out.push(start..i);
            start = i;
        }
    }
    if !truth.is_empty() {
        out.push(start..truth.len());
    }
    out
}

/// The samples at or after `warmup` \[s\].
pub fn after_warmup(time: &[f64], warmup: f64) -> Vec<bool> {
    time.iter().map(|&t| t >= warmup).collect()
}

/// The samples counted by the validation's accuracy: at or after `warmup` \[s\] and away from
/// every change of the truth, from `before` \[s\] ahead of it (one truth window: the truth is a
/// trailing-window estimate of its own, so it changes late) to `after` \[s\] past it, exclusive
/// (one analysis window: the identifier cannot report a response before it has seen a window
/// of it). A change is at the time of the first sample of the new truth.
pub fn away_from_changes<C: PartialEq>(
    time: &[f64],
    truth: &[C],
    warmup: f64,
    before: f64,
    after: f64,
) -> Vec<bool> {
    assert_eq!(time.len(), truth.len(), "time and truth differ in length");
    let changes: Vec<f64> = stretches(truth)
        .iter()
        .skip(1)
        .map(|s| time[s.start])
        .collect();
    time.iter()
        .map(|&t| t >= warmup && !changes.iter().any(|&c| t >= c - before && t < c + after))
        .collect()
}

/// The share of the samples marked in `counted` where `class` equals `truth`; NaN when no
/// sample is counted.
pub fn accuracy<C: PartialEq>(truth: &[C], class: &[C], counted: &[bool]) -> f64 {
    assert_eq!(truth.len(), class.len(), "truth and class differ in length");
    assert_eq!(
        truth.len(),
        counted.len(),
        "truth and counted differ in length"
    );
    let (mut n, mut right) = (0usize, 0usize);
    for ((t, c), &keep) in truth.iter().zip(class).zip(counted) {
        if keep {
            n += 1;
            right += usize::from(t == c);
        }
    }
    right as f64 / n as f64
}

/// How long the identifier took to report a response of the truth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Latency {
    /// A stretch shorter than two analysis windows (the first impacts before a response
    /// settles): not scored.
    Transient,
    /// An established response the identified class never settled on before it ended.
    Never,
    /// An established response reported this long \[s\] after the stretch's origin.
    After(f64),
}

/// One stretch of the truth other than "no touchdown", with its latency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Response {
    /// The response the truth shows over the stretch.
    pub class: OrbitClass,
    /// Where the latency is measured from \[s\]: the drop (the first sample) for the first
    /// established response, the start of the stretch for every later one and for a transient.
    pub from: f64,
    pub latency: Latency,
}

/// The latency of one response of the truth by the hold definition (see [`held_latencies`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldResponse {
    /// The response the truth shows over the stretch.
    pub class: OrbitClass,
    /// Where the stretch begins \[s\]: the first sample, a drop or a change of the response.
    pub from: f64,
    /// From `from` to the first sample after which the identified class equals the response
    /// for `hold` seconds \[s\]; None when that never happens within the stretch.
    pub latency: Option<f64>,
}

/// The latency of every established response of the truth by the hold definition: from the
/// start of its stretch to the first sample after which the identified class equals the
/// response and goes on equalling it for `hold` seconds, within the stretch. A stretch counts
/// as established when it lasts at least `2 · hold`; stretches of no touchdown are left out.
/// Linear in the number of samples.
pub fn held_latencies(
    time: &[f64],
    truth: &[OrbitClass],
    class: &[OrbitClass],
    hold: f64,
) -> Vec<HeldResponse> {
    assert_eq!(time.len(), truth.len(), "time and truth differ in length");
    assert_eq!(time.len(), class.len(), "time and class differ in length");
    let mut out = Vec::new();
    for s in stretches(truth) {
        let response = truth[s.start];
        if response == OrbitClass::NoTouchdown || time[s.end - 1] - time[s.start] < 2.0 * hold {
            continue;
        }
        let mut right_since = None;
        let mut latency = None;
        for k in s.clone() {
            if class[k] != response {
                right_since = None;
                continue;
            }
            let since = *right_since.get_or_insert(k);
            if time[k] - time[since] >= hold {
                latency = Some(time[since] - time[s.start]);
                break;
            }
        }
        out.push(HeldResponse {
            class: response,
            from: time[s.start],
            latency,
        });
    }
    out
}

/// The latency of every response of the truth, in order (stretches of no touchdown are left
/// out). A stretch lasting at least two analysis windows (`2 · window` \[s\] from its first to
/// its last sample) is an established response: its latency runs from its origin (see
/// [`Response::from`]) to the first sample after which the identified class equals the
/// response until the stretch ends, which may lie before the stretch when the identifier was
/// already right; shorter stretches are transients.
pub fn latencies(
    time: &[f64],
    truth: &[OrbitClass],
    class: &[OrbitClass],
    window: f64,
) -> Vec<Response> {
    assert_eq!(time.len(), truth.len(), "time and truth differ in length");
    assert_eq!(time.len(), class.len(), "time and class differ in length");
    let mut out = Vec::new();
    let mut first = true;
    for s in stretches(truth) {
        let response = truth[s.start];
        if response == OrbitClass::NoTouchdown {
            continue;
        }
        if time[s.end - 1] - time[s.start] < 2.0 * window {
            out.push(Response {
                class: response,
                from: time[s.start],
                latency: Latency::Transient,
            });
            continue;
        }
        let origin = if first { 0 } else { s.start };
        first = false;
        let latency = match class[s.clone()].iter().rposition(|&c| c != response) {
            // Wrong up to the last sample of the stretch.
            Some(last) if s.start + last == s.end - 1 => Latency::Never,
            Some(last) => Latency::After(time[s.start + last + 1] - time[origin]),
            // Right over the whole stretch: since when, back to the origin at most.
            None => {
                let mut settled = s.start;
                while settled > origin && class[settled - 1] == response {
                    settled -= 1;
                }
                Latency::After(time[settled] - time[origin])
            }
        };
        out.push(Response {
            class: response,
            from: time[origin],
            latency,
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use OrbitClass::{FullRub as F, NoTouchdown as N, Pendulum as P, RubBouncing as B};

    fn times(n: usize, dt: f64) -> Vec<f64> {
        (0..n).map(|k| k as f64 * dt).collect()
    }

    #[test]
    fn stretches_cover_the_sequence_and_split_at_every_change() {
        assert_eq!(stretches::<i32>(&[]), Vec::<Range<usize>>::new());
        assert_eq!(stretches(&[7]), vec![0..1]);
        assert_eq!(stretches(&[1, 1, 2, 2, 2, 1]), vec![0..2, 2..5, 5..6]);
    }

    #[test]
    fn accuracy_counts_only_the_marked_samples() {
        let truth = [1, 1, 2, 2];
        let class = [1, 0, 2, 0];
        assert_eq!(accuracy(&truth, &class, &[true; 4]), 0.5);
        assert_eq!(accuracy(&truth, &class, &[true, false, true, false]), 1.0);
        assert_eq!(accuracy(&truth, &class, &[false, true, false, true]), 0.0);
        assert!(accuracy(&truth, &class, &[false; 4]).is_nan());
    }

    #[test]
    fn warmup_and_change_exclusions() {
        // Times exact in binary, so the ends of the ranges are tested as they are written.
        let t = times(10, 0.125);
        assert_eq!(
            after_warmup(&t, 0.375),
            [
                false, false, false, true, true, true, true, true, true, true
            ]
        );
        // One change, at t[5] = 0.625: excluded from 0.625 - 0.25 = t[3] (inclusive) to
        // 0.625 + 0.25 = t[7] (exclusive); the warm-up removes t[0].
        let truth = [0, 0, 0, 0, 0, 1, 1, 1, 1, 1];
        let m = away_from_changes(&t, &truth, 0.125, 0.25, 0.25);
        let kept: Vec<usize> = (0..10).filter(|&i| m[i]).collect();
        assert_eq!(kept, vec![1, 2, 7, 8, 9]);
        // No change: only the warm-up.
        assert_eq!(
            away_from_changes(&t, &[3; 10], 0.125, 0.25, 0.25),
            after_warmup(&t, 0.125)
        );
    }

    #[test]
    fn latency_of_established_responses_transients_and_misses() {
        let dt = 0.01;
        // 0..3 none, 3..5 bouncing (transient: 0.01 s long), 5..30 pendulum (established, the
        // identifier right from sample 12 on), 30..60 full rub (never settled: wrong at its end).
        let mut truth = vec![N; 3];
        truth.extend([B; 2]);
        truth.extend([P; 25]);
        truth.extend([F; 30]);
        let mut class = vec![N; 12];
        class.extend([P; 28]);
        class.extend([F; 19]);
        class.push(P);
        let t = times(truth.len(), dt);
        let r = latencies(&t, &truth, &class, 0.05);
        assert_eq!(r.len(), 3);
        assert_eq!(
            r[0],
            Response {
                class: B,
                from: t[3],
                latency: Latency::Transient
            }
        );
        // The first established response is timed from the drop.
        assert_eq!(r[1].class, P);
        assert_eq!(r[1].from, 0.0);
        assert_eq!(r[1].latency, Latency::After(t[12]));
        assert_eq!(
            r[2],
            Response {
                class: F,
                from: t[30],
                latency: Latency::Never
            }
        );
    }

    #[test]
    fn a_response_already_reported_counts_from_its_origin() {
        let dt = 0.01;
        // The first established response (pendulum from sample 5), reported from sample 2
        // on: timed from the drop, right since sample 2.
        let mut truth = vec![N; 5];
        truth.extend([P; 25]);
        let mut class = vec![N; 2];
        class.extend([P; 28]);
        let t = times(truth.len(), dt);
        let r = latencies(&t, &truth, &class, 0.05);
        assert_eq!(r.len(), 1);
        assert_eq!((r[0].from, r[0].latency), (0.0, Latency::After(t[2])));

        // A later response (full rub from sample 20) reported from sample 17 on: timed from
        // its own start, so 0, never negative; the pendulum before it ends wrong, so never.
        let mut truth = vec![P; 20];
        truth.extend([F; 20]);
        let mut class = vec![P; 17];
        class.extend([F; 23]);
        let t = times(truth.len(), dt);
        let r = latencies(&t, &truth, &class, 0.05);
        assert_eq!((r[0].from, r[0].latency), (0.0, Latency::Never));
        assert_eq!((r[1].from, r[1].latency), (t[20], Latency::After(0.0)));
    }

    /// The hold definition: the first sample after which the class stays right for the hold,
    /// flicker before it restarting the count; short stretches and no touchdown left out.
    #[test]
    fn a_held_latency_waits_for_the_hold() {
        let dt = 0.01;
        // Bouncing from sample 3 (30 ms), reported at 5, lost at 8, right from 10 to the end.
        let mut truth = vec![N; 3];
        truth.extend([B; 17]);
        let mut class = vec![N; 5];
        class.extend([B; 3]);
        class.extend([P; 2]);
        class.extend([B; 10]);
        let t = times(truth.len(), dt);
        let r = held_latencies(&t, &truth, &class, 0.05);
        assert_eq!(r.len(), 1);
        assert_eq!(r[0].class, B);
        assert!((r[0].from - t[3]).abs() < 1e-12);
        assert!((r[0].latency.unwrap() - (t[10] - t[3])).abs() < 1e-12);
        // Never right for the hold within the stretch: never found.
        let class: Vec<_> = (0..20).map(|k| if k % 4 == 0 { P } else { B }).collect();
        let r = held_latencies(&t, &truth, &class, 0.05);
        assert_eq!(r[0].latency, None);
        // A stretch shorter than two holds is not established.
        let r = held_latencies(&t, &truth, &class, 0.1);
        assert!(r.is_empty());
    }
}
