//! The randomised fault benchmark's generator: the same seed gives the same run on one thread
//! or two, every run it draws is a valid scenario, and bad ranges are errors naming the field.

use ftarm_system::Scenario;
use ftarm_system::run::Setup;
use ftarm_system::scenario::{FaultDrawOptions, random_fault_scenario};

fn draw_in_pool(threads: usize, seeds: std::ops::Range<u64>) -> Vec<String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        seeds
            .map(|s| {
                random_fault_scenario(s, &FaultDrawOptions::default())
                    .unwrap()
                    .to_toml_string()
            })
            .collect()
    })
}

#[test]
fn the_same_seed_draws_the_same_run_on_one_thread_or_two() {
    let one = draw_in_pool(1, 100..112);
    let two = draw_in_pool(2, 100..112);
    assert_eq!(one, two);
    // And the draws differ from seed to seed.
    let distinct: std::collections::HashSet<_> = one.iter().collect();
    assert_eq!(distinct.len(), one.len());
}

#[test]
fn every_drawn_run_is_a_valid_scenario_that_reads_back_equal() {
    for seed in 200..212 {
        let s = random_fault_scenario(seed, &FaultDrawOptions::default()).unwrap();
        let text = s.to_toml_string();
        let back = Scenario::from_toml_str(&text, "drawn", std::path::Path::new(".")).unwrap();
        assert_eq!(back.to_toml_string(), text, "seed {seed}");
        let setup = Setup::new(&s, "drawn").unwrap();
        assert!(
            !setup.faults.is_empty() && setup.faults.len() <= 3,
            "seed {seed}"
        );
        let mut joints: Vec<usize> = setup.faults.iter().map(|f| f.joint).collect();
        joints.sort_unstable();
        joints.dedup();
        assert_eq!(
            joints.len(),
            setup.faults.len(),
            "seed {seed}: one joint twice"
        );
    }
}

#[test]
fn bad_ranges_are_errors_naming_the_field() {
    let cases = [
        (
            FaultDrawOptions {
                rho: [0.9, 0.1],
                ..Default::default()
            },
            "rho",
        ),
        (
            FaultDrawOptions {
                velocity_scale: [0.1, 1.5],
                ..Default::default()
            },
            "velocity_scale",
        ),
        (
            FaultDrawOptions {
                additive: [f64::NAN, 1.0],
                ..Default::default()
            },
            "additive",
        ),
        (
            FaultDrawOptions {
                attempts: 0,
                ..Default::default()
            },
            "attempts",
        ),
        (
            FaultDrawOptions {
                base: "no_such_scenario".into(),
                ..Default::default()
            },
            "no_such_scenario",
        ),
    ];
    for (options, name) in cases {
        let e = random_fault_scenario(0, &options).unwrap_err().to_string();
        assert!(e.contains(name), "{name}: {e}");
    }
}

/// Asked for, the generator draws the state-dependent faults within their ranges and repeats
/// the task; the default draws neither, and too many round trips are an error.
#[test]
fn state_dependent_faults_and_round_trips_are_drawn_when_asked_for() {
    use ftarm_system::scenario::{DrawnKind, FaultKindName};
    let o = FaultDrawOptions {
        kinds: DrawnKind::STATE_DEPENDENT.to_vec(),
        faults: [1, 1],
        cycles: 3,
        ..Default::default()
    };
    let mut seen = std::collections::HashSet::new();
    for seed in 300..312 {
        let s = random_fault_scenario(seed, &o).unwrap();
        assert_eq!(s.task.cycles, Some(3));
        let f = &s.faults[0];
        seen.insert(format!("{:?}", f.kind));
        match f.kind {
            FaultKindName::Gear => {
                // Scaled by the joint's effort share (at most 1).
                assert!(f.amplitude.unwrap() <= o.gear_amplitude[1]);
                let p = f.pitch.unwrap();
                assert!((o.gear_pitch[0]..=o.gear_pitch[1]).contains(&p));
                assert!((0.0..=std::f64::consts::TAU).contains(&f.phase.unwrap()));
            }
            FaultKindName::Friction => {
                assert!(f.viscous.unwrap() <= o.friction_viscous[1]);
                assert!(f.coulomb.unwrap() <= o.friction_coulomb[1]);
            }
            other => panic!("seed {seed}: {other:?} drawn"),
        }
        assert!(Setup::new(&s, "drawn").is_ok());
    }
    assert_eq!(seen.len(), 2, "{seen:?}");
    for seed in 300..320 {
        let s = random_fault_scenario(seed, &FaultDrawOptions::default()).unwrap();
        assert!(s.task.cycles.is_none());
        assert!(
            s.faults
                .iter()
                .all(|f| !matches!(f.kind, FaultKindName::Gear | FaultKindName::Friction))
        );
    }
    let too_many = FaultDrawOptions {
        cycles: 101,
        ..Default::default()
    };
    let e = random_fault_scenario(0, &too_many).unwrap_err().to_string();
    assert!(e.contains("cycles"), "{e}");
}
