//! Dose maps from readings, checked on a field made from a known source: readings taken on a
//! surveyor's grid, the error of the map at points held back from it, and the dose of a plan
//! made on the map, measured in the true field.

mod common;
use common::*;
use ftarm_plan::dose::DoseField;
use ftarm_plan::planners::astar::plan;
use ftarm_plan::planners::metrics::trajectory_dose;
use ftarm_plan::survey::{Interpolation, Survey};
use ftarm_plan::{AStarOptions, Scene, Source, Variant};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};

/// The paper's scene with a 2 Sv/h-at-1-m source beside the boxes, and a background.
fn truth() -> Scene {
    let mut s = Scene::builtin("seed3boxes").unwrap();
    s.sources.push(Source {
        name: "hot".into(),
        position: Vector3::new(0.3, 0.0, 0.45),
        dose_rate_at_1m: 2.0,
    });
    s.background_dose_rate = 1e-4;
    s
}

/// Readings every 0.2 m over the arm's reach (0.9 m around the base, above the floor), none
/// within 10 cm of the source (a surveyor does not put a probe on it).
fn survey_grid(field: &DoseField, source: &Vector3<f64>) -> (Vec<Vector3<f64>>, Vec<f64>) {
    let mut points = Vec::new();
    for i in -5..=5 {
        for j in -5..=5 {
            for k in 0..=5 {
                let p = Vector3::new(i as f64 * 0.2, j as f64 * 0.2, k as f64 * 0.2);
                if p.norm() <= 1.0 && (p - source).norm() >= 0.1 {
                    points.push(p);
                }
            }
        }
    }
    let rates = points.iter().map(|p| field.rate(p)).collect();
    (points, rates)
}

/// Median and 90th percentile of |ln(map / truth)| at `n` random points within the reach and
/// at least 15 cm from the source, off the grid (seed `seed`).
fn held_back_error(
    map: &Survey,
    field: &DoseField,
    source: &Vector3<f64>,
    seed: u64,
) -> (f64, f64) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut errors = Vec::new();
    while errors.len() < 300 {
        let p = Vector3::new(
            rng.random_range(-0.9..0.9),
            rng.random_range(-0.9..0.9),
            rng.random_range(0.0..0.9),
        );
        if p.norm() > 0.9 || (p - source).norm() < 0.15 {
            continue;
        }
        errors.push((map.rate(&p) / field.rate(&p)).ln().abs());
    }
    errors.sort_by(f64::total_cmp);
    (errors[errors.len() / 2], errors[errors.len() * 9 / 10])
}

#[test]
fn survey_maps_of_a_known_source_are_close_off_the_readings() {
    let scene = truth();
    let field = DoseField::of_scene(&scene, 0.0).unwrap();
    let source = scene.sources[0].position;
    let (points, rates) = survey_grid(&field, &source);
    let mut figures = Vec::new();
    for method in [
        Interpolation::InverseDistance { power: 2.0 },
        Interpolation::RadialBasis,
    ] {
        let map = Survey::new(points.clone(), rates.clone(), method).unwrap();
        let (median, p90) = held_back_error(&map, &field, &source, 7);
        eprintln!(
            "{}: {} readings, held-back |ln(map/truth)| median {median:.3}, 90th percentile {p90:.3}",
            method.name(),
            points.len()
        );
        figures.push((median, p90));
    }
    let (idw, rbf) = (figures[0], figures[1]);
    // The spline follows the inverse square between readings far better than Shepard's
    // weighting, which flattens every bump towards the mean.
    assert!(rbf.0 < idw.0 && rbf.1 < idw.1, "rbf {rbf:?}, idw {idw:?}");
    assert!(rbf.0 < 0.1 && rbf.1 < 0.3, "rbf {rbf:?}");
}

#[test]
fn a_plan_on_the_map_avoids_the_dose_like_a_plan_on_the_source() {
    let truth = truth();
    let field = DoseField::of_scene(&truth, 0.0).unwrap();
    let source = truth.sources[0].position;
    let (points, rates) = survey_grid(&field, &source);
    let mapped = Scene {
        sources: Vec::new(),
        background_dose_rate: 0.0,
        survey: Some(Survey::new(points, rates, Interpolation::RadialBasis).unwrap()),
        ..truth.clone()
    };
    let w = ur5_world(&truth.obstacles);
    // A weighted search (within 3x of the lattice optimum): the exact one at a strong dose
    // weight runs out of expansions here.
    let opts = AStarOptions {
        weights: [0.5, 0.0, 0.5],
        inflation: 3.0,
        ..AStarOptions::default()
    };
    let blind = AStarOptions {
        weights: [1.0, 0.0, 0.0],
        ..AStarOptions::default()
    };
    // The dose of a path run at 0.5 rad/s along it, sampled every 0.01 rad, in the true field.
    let dose = |path: &[Vec<f64>]| {
        let (t, dense) = timed(path);
        trajectory_dose(&w, &truth, &t, &dense, 0.0).unwrap()
    };
    let on_truth = plan(&w, &truth, &START, &GOAL, Variant::Improved, &opts).unwrap();
    let on_map = plan(&w, &mapped, &START, &GOAL, Variant::Improved, &opts).unwrap();
    let dose_blind = plan(&w, &truth, &START, &GOAL, Variant::Improved, &blind).unwrap();
    for r in [&on_truth, &on_map, &dose_blind] {
        assert!(r.success(), "{}", r.reason);
    }
    let (d_truth, d_map, d_blind) = (
        dose(&on_truth.path),
        dose(&on_map.path),
        dose(&dose_blind.path),
    );
    eprintln!(
        "dose in the true field: planned on the source {:.3} mSv, on the map {:.3} mSv, dose-blind {:.3} mSv",
        d_truth * 1e3,
        d_map * 1e3,
        d_blind * 1e3
    );
    assert!(
        d_map < d_blind,
        "the map's plan takes no less dose than the dose-blind one"
    );
    assert!(d_map < 1.5 * d_truth, "{d_map} vs {d_truth}");
}
