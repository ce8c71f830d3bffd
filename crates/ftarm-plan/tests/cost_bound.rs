//! The refinement's first look at a step, `CostModel::without_clearance`, is a lower bound on
//! the terms `weighed_at` measures: the same manipulability, limit penalty and dose rate, and
//! a penalty short of b's exactly by the clearance's share; completed by `with_clearance`, the
//! same terms to the bit. Were it ever above, the refinement would drop steps that pay.

mod common;
use common::*;
use ftarm_plan::collision::CollisionData;
use ftarm_plan::dose::DoseField;
use ftarm_plan::dose_points::ArmPoints;
use ftarm_plan::planners::cost::{CostModel, SAFE_CLEARANCE, Weights};
use ftarm_plan::{Scene, Source};
use nalgebra::Vector3;

#[test]
fn the_cost_without_clearance_bounds_the_measured_cost_from_below() {
    let world = ur5_world(&three_boxes());
    let mut scene = Scene::builtin("seed3boxes").unwrap();
    scene.sources.push(Source {
        name: "hot".into(),
        position: Vector3::new(0.5, 0.1, 0.5),
        dose_rate_at_1m: 5.0,
    });
    let dose = DoseField::of_scene(&scene, 0.0).unwrap();
    let tool = world.model.default_frame();
    let points = ArmPoints::resolve(&world.model, None).unwrap();
    let mut cd = CollisionData::new(&world);
    let (mut near, mut far) = (0, 0);
    for l in [[0.4, 0.3, 0.3], [0.1, 0.9, 0.0], [0.2, 0.2, 0.6]] {
        let mut costs = CostModel::new(
            &world,
            Weights::new(l).unwrap(),
            dose.clone(),
            tool,
            points.clone(),
            &START,
            &GOAL,
        );
        assert!(costs.measures_clearance());
        for q in random_configs(2000, 17) {
            let exact = costs.weighed_at(&mut cd, &q);
            let looked = costs.without_clearance(&q);
            assert_eq!(costs.with_clearance(&mut cd, &q, &looked), exact, "{q:?}");
            let bound = looked.bound;
            assert_eq!(bound.dose_rate, exact.dose_rate, "{q:?}");
            assert_eq!(bound.manipulability, exact.manipulability, "{q:?}");
            assert!(bound.penalty <= exact.penalty, "{q:?}");
            assert!(costs.edge(0.1, &bound) <= costs.edge(0.1, &exact), "{q:?}");
            let p_clear = (1.0 - exact.clearance / SAFE_CLEARANCE).clamp(0.0, 1.0);
            assert!(
                (exact.penalty - bound.penalty - p_clear / 3.0).abs() < 1e-12,
                "{q:?}"
            );
            if p_clear > 0.0 {
                near += 1;
            } else {
                assert_eq!(bound.penalty, exact.penalty, "{q:?}");
                far += 1;
            }
        }
    }
    // Both sides of the clearance threshold were seen.
    assert!(near > 100 && far > 100, "near {near}, far {far}");
}
