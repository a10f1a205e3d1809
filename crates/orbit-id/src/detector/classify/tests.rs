//! The rule on cues given directly: every branch and the boundaries between them.

use super::super::spectra::XLine;
use super::*;

fn settings() -> Settings {
    Settings::derived(0.25e-3, 10e3)
}

/// A swing at the bottom of the bore: in contact, planar, narrow, centre far below.
fn pendulum() -> Cues {
    Cues {
        mean_radius: 1.0,
        paper_mean_radius: 1.0,
        x_line: XLine {
            frequency: 31.5,
            significant: true,
        },
        z_line: ZLine::Planar,
        amplitude: 0.3,
        centroid: 0.95,
        shortfall: 0.0,
        texture: 0.01,
        envelope_share: 0.9,
        noise: 0.0,
        fast_motion: 0.0,
    }
}

/// A backward whirl round the bore.
fn whirl() -> Cues {
    Cues {
        x_line: XLine {
            frequency: 700.0,
            significant: true,
        },
        z_line: ZLine::Whirl { frequency: -700.0 },
        amplitude: 1.0,
        centroid: 0.01,
        ..pendulum()
    }
}

/// In contact, no significant line, amplitude and centre at their splits: every vote 0.
fn neutral(s: &Settings) -> Cues {
    Cues {
        x_line: XLine {
            frequency: 500.0,
            significant: false,
        },
        z_line: ZLine::Absent,
        amplitude: s.amplitude_split,
        centroid: s.centroid_split,
        ..pendulum()
    }
}

/// The documented confidence of a threshold decision at distance `d`.
fn documented_margin(d: f64) -> f64 {
    0.5 + 0.5 * (d.max(0.0) / 0.02).tanh()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12
}

#[test]
fn step_one_decides_by_the_mean_radius_at_its_two_thresholds() {
    let s = settings();
    for base in [pendulum(), whirl()] {
        let at = |rho: f64| {
            classify(
                &Cues {
                    mean_radius: rho,
                    ..base
                },
                &s,
            )
        };
        let v = at(0.2);
        assert_eq!(v.class, OrbitClass::NoTouchdown);
        assert!(close(v.confidence, documented_margin(0.3)), "{v:?}");
        assert_eq!(
            v.full_rub_score, 0.0,
            "no contact vote is reported out of contact"
        );
        let v = at(s.no_touchdown_ratio - 1e-9);
        assert_eq!(v.class, OrbitClass::NoTouchdown);
        assert!(close(v.confidence, documented_margin(1e-9)), "{v:?}");
        // The threshold itself is the next class, decided at the margin's middle.
        let v = at(s.no_touchdown_ratio);
        assert_eq!(v.class, OrbitClass::RubBouncing);
        assert_eq!(v.confidence, 0.5);
        let v = at(0.8);
        assert_eq!(v.class, OrbitClass::RubBouncing);
        assert!(
            close(v.confidence, documented_margin(s.contact_ratio - 0.8)),
            "{v:?}"
        );
        assert_eq!(v.full_rub_score, 0.0);
        let v = at(0.55);
        assert!(close(v.confidence, documented_margin(0.05)), "{v:?}");
        assert_ne!(at(s.contact_ratio).class, OrbitClass::RubBouncing);
        assert_eq!(at(s.contact_ratio - 1e-9).class, OrbitClass::RubBouncing);
    }
}

#[test]
fn the_full_rub_score_is_the_mean_of_the_votes_present() {
    let s = settings();
    let split = s.split_frequency;
    // Only the two geometric votes, both at their splits: 0.
    let neutral = neutral(&s);
    assert_eq!(full_rub_score(&neutral, &s), 0.0);
    let amp = Cues {
        amplitude: s.amplitude_split + 0.1,
        ..neutral
    };
    assert!(close(full_rub_score(&amp, &s), 1f64.tanh() / 2.0));
    let centre = Cues {
        centroid: s.centroid_split + 0.05,
        ..neutral
    };
    assert!(close(full_rub_score(&centre, &s), -(0.5f64.tanh()) / 2.0));
    // A significant line of x votes tanh(1.5·log₂(|f|/split)): 0 at the split, ±tanh(1.5)
    // an octave either side, whatever the sign of f.
    for (f, vote) in [
        (split, 0.0),
        (2.0 * split, 1.5f64.tanh()),
        (-2.0 * split, 1.5f64.tanh()),
        (0.5 * split, -(1.5f64.tanh())),
        (0.0, -1.0),
    ] {
        let c = Cues {
            x_line: XLine {
                frequency: f,
                significant: true,
            },
            ..neutral
        };
        assert!(close(full_rub_score(&c, &s), vote / 3.0), "{f}");
    }
    // The line of z: its frequency vote when it is a whirl, −0.9 when planar.
    let planar = Cues {
        z_line: ZLine::Planar,
        ..neutral
    };
    assert!(close(full_rub_score(&planar, &s), -0.9 / 3.0));
    let whirling = Cues {
        z_line: ZLine::Whirl {
            frequency: -4.0 * split,
        },
        ..neutral
    };
    assert!(close(full_rub_score(&whirling, &s), 3f64.tanh() / 3.0));
    // All four.
    let all = Cues {
        x_line: XLine {
            frequency: 2.0 * split,
            significant: true,
        },
        amplitude: s.amplitude_split + 0.1,
        ..whirling
    };
    let want = (1.5f64.tanh() + 3f64.tanh() + 1f64.tanh()) / 4.0;
    assert!(close(full_rub_score(&all, &s), want));
}

#[test]
fn in_contact_a_positive_score_is_full_rub() {
    let s = settings();
    let c = whirl();
    let v = classify(&c, &s);
    let score = full_rub_score(&c, &s);
    assert!(score > 0.9, "{score}");
    assert_eq!(v.class, OrbitClass::FullRub);
    assert_eq!(v.full_rub_score, score);
    let want = documented_margin(c.mean_radius - s.contact_ratio) * (0.5 + 0.5 * score);
    assert!(close(v.confidence, want), "{v:?}");
    // A score of exactly 0 is not a full rub.
    let neutral = neutral(&s);
    assert_eq!(classify(&neutral, &s).class, OrbitClass::Pendulum);
    // A whirl's shortfall is the race orbiting with it, not a flight; a rough texture alone
    // is not either.
    let short = Cues {
        shortfall: 3.0 * s.shortfall_ratio,
        ..c
    };
    assert_eq!(classify(&short, &s).class, OrbitClass::FullRub);
    let rough = Cues { texture: 0.5, ..c };
    assert_eq!(classify(&rough, &s).class, OrbitClass::FullRub);
}

#[test]
fn a_whirl_rougher_than_any_contact_that_falls_short_of_the_wall_is_bouncing() {
    let s = settings();
    let noise = 0.1;
    let limit = WHIRL_TEXTURE + TEXTURE_BOUNCE_NOISE * noise;
    let thrown = Cues {
        texture: limit + 0.01,
        shortfall: 2.0 * s.shortfall_ratio,
        mean_radius: 1.0,
        noise,
        ..whirl()
    };
    let v = classify(&thrown, &s);
    assert_eq!(v.class, OrbitClass::RubBouncing);
    assert_eq!(v.full_rub_score, full_rub_score(&thrown, &s));
    // Each of the three conditions at its boundary keeps the whirl.
    for c in [
        Cues {
            texture: limit,
            ..thrown
        },
        Cues {
            shortfall: s.shortfall_ratio,
            ..thrown
        },
        Cues {
            mean_radius: WHIRL_TEXTURE_MAX_RATIO,
            ..thrown
        },
    ] {
        assert_eq!(classify(&c, &s).class, OrbitClass::FullRub, "{c:?}");
    }
}

#[test]
fn in_contact_without_a_whirl_the_shortfall_or_the_texture_tells_bouncing() {
    let s = settings();
    let p = pendulum();
    assert_eq!(classify(&p, &s).class, OrbitClass::Pendulum);
    // The shortfall: above its threshold bouncing, at it not.
    let at = Cues {
        shortfall: s.shortfall_ratio,
        ..p
    };
    assert_eq!(classify(&at, &s).class, OrbitClass::Pendulum);
    let above = Cues {
        shortfall: 1.5 * s.shortfall_ratio,
        ..p
    };
    let v = classify(&above, &s);
    assert_eq!(v.class, OrbitClass::RubBouncing);
    // Distance: the excess over the threshold, on a scale half the shortfall threshold wide.
    let d = 0.5 * s.shortfall_ratio * (0.02 / (0.5 * s.shortfall_ratio));
    assert!(close(v.confidence, documented_margin(d)), "{v:?}");
    assert_eq!(v.full_rub_score, full_rub_score(&above, &s));
    // The texture: above 0.04 + 0.15·noise bouncing, at it not.
    for noise in [0.0, 0.1] {
        let limit = TEXTURE_BOUNCE + TEXTURE_BOUNCE_NOISE * noise;
        let at = Cues {
            texture: limit,
            noise,
            ..p
        };
        assert_eq!(classify(&at, &s).class, OrbitClass::Pendulum, "{noise}");
        let above = Cues {
            texture: limit + 0.02,
            noise,
            ..p
        };
        let v = classify(&above, &s);
        assert_eq!(v.class, OrbitClass::RubBouncing, "{noise}");
        assert!(close(v.confidence, documented_margin(0.01)), "{v:?}");
    }
    // The bouncing confidence is capped by the distance of ρ from the no-touchdown threshold.
    let deep = Cues {
        shortfall: 0.5,
        ..p
    };
    let v = classify(&deep, &s);
    assert!(
        close(v.confidence, documented_margin(1.0 - s.no_touchdown_ratio)),
        "{v:?}"
    );
    // Without the bore estimator the texture does not decide; the shortfall still does.
    let off = Settings {
        bore_estimation: false,
        ..s.clone()
    };
    let rough = Cues { texture: 0.5, ..p };
    assert_eq!(classify(&rough, &off).class, OrbitClass::Pendulum);
    assert_eq!(classify(&rough, &s).class, OrbitClass::RubBouncing);
    assert_eq!(classify(&above, &off).class, OrbitClass::RubBouncing);
}

#[test]
fn pendulum_confidence_is_the_nearest_threshold_times_the_vote_against_full_rub() {
    let s = settings();
    let p = Cues {
        mean_radius: 1.01,
        shortfall: 0.008,
        texture: 0.035,
        ..pendulum()
    };
    let v = classify(&p, &s);
    assert_eq!(v.class, OrbitClass::Pendulum);
    let score = full_rub_score(&p, &s);
    assert!(score < -0.5, "{score}");
    assert_eq!(v.full_rub_score, score);
    let to_contact = 1.01 - s.contact_ratio;
    let to_shortfall = (s.shortfall_ratio - 0.008) * (0.02 / (0.5 * s.shortfall_ratio));
    let to_texture = (TEXTURE_BOUNCE - 0.035) * (0.02 / TEXTURE_BOUNCE);
    let d = to_contact.min(to_shortfall).min(to_texture);
    assert_eq!(d, to_texture, "the texture is nearest here");
    let want = documented_margin(d) * (0.5 - 0.5 * score);
    assert!(close(v.confidence, want), "{v:?} vs {want}");
}

#[test]
fn the_paper_class_reads_the_plain_mean_radius_and_the_peak_of_x_whatever_its_tests() {
    let s = settings();
    // The noise-corrected radius says contact; the plain one about the sensor zero does not.
    let c = Cues {
        paper_mean_radius: 0.3,
        ..pendulum()
    };
    assert_eq!(paper_class(&c, &s), OrbitClass::NoTouchdown);
    assert_eq!(classify(&c, &s).class, OrbitClass::Pendulum);
    // A peak of x that failed the line tests still decides the paper's second step.
    let c = Cues {
        x_line: XLine {
            frequency: 700.0,
            significant: false,
        },
        ..pendulum()
    };
    assert_eq!(paper_class(&c, &s), OrbitClass::FullRub);
    assert_eq!(classify(&c, &s).class, OrbitClass::Pendulum);
    assert_eq!(paper_class(&pendulum(), &s), OrbitClass::Pendulum);
    let c = Cues {
        paper_mean_radius: 0.8,
        ..whirl()
    };
    assert_eq!(paper_class(&c, &s), OrbitClass::RubBouncing);
}

#[test]
fn fast_radial_motion_beyond_the_sensor_resolution_is_bouncing_unless_it_whirls() {
    let s = settings();
    let floor = FAST_OVER_LINE_AMPLITUDE * s.min_line_amplitude / s.clearance;
    let just_below = Cues {
        fast_motion: 0.9 * floor,
        ..pendulum()
    };
    assert_eq!(classify(&just_below, &s).class, OrbitClass::Pendulum);
    let above = Cues {
        fast_motion: 2.0 * floor,
        ..pendulum()
    };
    let v = classify(&above, &s);
    assert_eq!(v.class, OrbitClass::RubBouncing);
    assert!(v.confidence > 0.5, "{v:?}");
    // A whirl moves fast by itself: the vote of the contact cues comes first.
    let whirling = Cues {
        fast_motion: 10.0 * floor,
        ..whirl()
    };
    assert_eq!(classify(&whirling, &s).class, OrbitClass::FullRub);
    // With the estimator off the rule is the one before it: mean radius and shortfall.
    let off = Settings {
        bore_estimation: false,
        ..settings()
    };
    assert_eq!(classify(&above, &off).class, OrbitClass::Pendulum);
}
