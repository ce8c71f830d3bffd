//! Collision queries and edge checks on the built-in UR5 and the paper's three boxes.

mod common;
use common::*;
use ftarm_model::spatial::Se3;
use ftarm_plan::{CollisionData, CollisionWorld, EdgeMode, Obstacle, ShapeSpec, WorldOptions};
use nalgebra::Vector3;
use std::sync::Arc;

fn lerp(a: &[f64], b: &[f64], s: f64) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + s * (y - x)).collect()
}

#[test]
fn the_papers_start_and_goal_are_free_and_the_straight_line_is_not() {
    let w = ur5_world(&three_boxes());
    let mut cd = CollisionData::new(&w);
    assert!(!cd.in_collision(&w, &START));
    assert!(!cd.in_collision(&w, &GOAL));
    let e = cd.check_edge(&w, &START, &GOAL, EdgeMode::Certified);
    assert!(!e.free);
    // The reported place really collides.
    assert!(cd.in_collision(&w, &lerp(&START, &GOAL, e.s)));
    let names = w.pair_names(e.pair);
    assert!(names.1.starts_with("box_"), "{names:?}");
}

#[test]
fn in_collision_agrees_with_the_sign_of_the_clearance() {
    let w = ur5_world(&three_boxes());
    let mut cd = CollisionData::new(&w);
    let (mut hits, mut free) = (0, 0);
    for q in random_configs(600, 7) {
        let c = cd.clearance(&w, &q);
        let hit = cd.in_collision(&w, &q);
        if hit {
            hits += 1;
            assert!(
                c.distance <= 1e-9,
                "{q:?}: colliding but clearance {}",
                c.distance
            );
        } else {
            free += 1;
            assert!(
                c.distance > -1e-9,
                "{q:?}: free but clearance {}",
                c.distance
            );
        }
    }
    assert!(hits > 50 && free > 50, "{hits} colliding, {free} free");
}

#[test]
fn clearance_is_the_minimum_over_every_pair() {
    let w = ur5_world(&three_boxes());
    let mut cd = CollisionData::new(&w);
    for q in random_configs(200, 3) {
        let c = cd.clearance(&w, &q);
        if c.distance <= 0.0 {
            continue;
        }
        // Brute force: the exact distance of every pair (the pruning is what is tested here;
        // `closed_form_pairs_agree_with_parrys_gjk` tests the distances).
        cd.update(&w, &q);
        let (best, pair) = w
            .pairs
            .iter()
            .map(|&(i, j)| (cd.pair_distance(&w, i, j), (i, j)))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap();
        assert!(
            (best - c.distance).abs() < 1e-12,
            "{q:?}: {best} vs {}",
            c.distance
        );
        assert_eq!(pair, c.pair);
    }
}

#[test]
fn closed_form_pairs_agree_with_parrys_gjk() {
    // Obstacles of every primitive kind around the arm, so that capsule, ball, box and
    // cylinder pairs all occur.
    let model = Arc::new(ftarm_model::builtin("ur5").unwrap());
    let at =
        |x: f64, y: f64, z: f64| Se3::new(nalgebra::Matrix3::identity(), Vector3::new(x, y, z));
    let obstacles = vec![
        Obstacle {
            name: "box".into(),
            shape: ShapeSpec::Box {
                half_extents: [0.1, 0.2, 0.15],
            },
            pose: at(0.4, 0.2, 0.3),
            attenuation: None,
        },
        Obstacle {
            name: "ball".into(),
            shape: ShapeSpec::Sphere { radius: 0.12 },
            pose: at(-0.3, 0.3, 0.4),
            attenuation: None,
        },
        Obstacle {
            name: "pipe".into(),
            shape: ShapeSpec::Capsule {
                radius: 0.05,
                half_length: 0.3,
            },
            pose: at(0.0, -0.4, 0.3),
            attenuation: None,
        },
        Obstacle {
            name: "drum".into(),
            shape: ShapeSpec::Cylinder {
                radius: 0.15,
                half_length: 0.2,
            },
            pose: at(-0.4, -0.3, 0.2),
            attenuation: None,
        },
    ];
    let options = WorldOptions {
        never_collide_budget: 0,
        ..WorldOptions::default()
    };
    let w = CollisionWorld::new(model, &obstacles, &options).unwrap();
    let mut cd = CollisionData::new(&w);
    let (mut compared, mut hits) = (0, 0);
    for q in random_configs(400, 41) {
        cd.update(&w, &q);
        let poses: Vec<_> = (0..w.objects.len())
            .map(|k| ftarm_plan::collision::convert::se3_to_pose(&cd_world_pose(&w, &q, k)))
            .collect();
        for &(i, j) in &w.pairs {
            let (a, b) = (&*w.objects[i].shape, &*w.objects[j].shape);
            let gjk = parry3d_f64::query::distance(&poses[i], a, &poses[j], b)
                .unwrap()
                .distance;
            let ours = cd.pair_distance(&w, i, j);
            // GJK stops within some micrometres on round shapes; the closed forms are exact.
            assert!(
                (ours - gjk).abs() < 5e-5,
                "{:?}: {ours} vs {gjk}",
                w.pair_names((i, j))
            );
            compared += 1;
        }
        let hit = cd.in_collision(&w, &q);
        let gjk_hit = w.pairs.iter().any(|&(i, j)| {
            parry3d_f64::query::intersection_test(
                &poses[i],
                &*w.objects[i].shape,
                &poses[j],
                &*w.objects[j].shape,
            )
            .unwrap()
            .intersecting
        });
        let c = cd.clearance(&w, &q).distance;
        if c.abs() > 1e-4 {
            assert_eq!(hit, gjk_hit, "{q:?}");
        }
        hits += hit as usize;
    }
    assert!(
        compared > 10_000 && hits > 50,
        "{compared} pairs, {hits} colliding"
    );
}

/// World pose of object k at q, from the model's FK (independent of the workspace).
fn cd_world_pose(w: &CollisionWorld, q: &[f64], k: usize) -> Se3 {
    let mut data = ftarm_model::Data::new(&w.model);
    ftarm_model::forward_kinematics(&w.model, &mut data, q);
    data.o_m_i[w.objects[k].joint].compose(&w.objects[k].local)
}

#[test]
fn no_point_of_a_link_moves_farther_than_the_reach_bound() {
    let w = ur5_world(&[]);
    let configs: Vec<Vec<f64>> = random_configs(100, 11).iter().map(|q| q.to_vec()).collect();
    assert_reach_bounds_hold(&w, &configs);
}

/// For pairs of configurations, every support point of every moving object moves no farther
/// than its reach bound says.
fn assert_reach_bounds_hold(w: &CollisionWorld, configs: &[Vec<f64>]) {
    let dirs: Vec<parry3d_f64::math::Vector> = random_configs(20, 12)
        .iter()
        .map(|v| parry3d_f64::math::Vector::new(v[0], v[1], v[2]).normalize())
        .collect();
    for pair in configs.chunks(2).filter(|p| p.len() == 2) {
        let (qa, qb) = (&pair[0], &pair[1]);
        for (k, o) in w.objects.iter().enumerate() {
            if o.joint == 0 {
                continue;
            }
            let bound: f64 = w
                .reach_of_object(k)
                .iter()
                .zip(qa.iter().zip(qb))
                .map(|(r, (a, b))| r * (b - a).abs())
                .sum();
            let (xa, xb) = (cd_world_pose(w, qa, k), cd_world_pose(w, qb, k));
            let support = o.shape.as_support_map().unwrap();
            for d in &dirs {
                let p =
                    ftarm_plan::collision::convert::vec_from_parry(support.local_support_point(*d));
                let moved = (xa.act_point(&p) - xb.act_point(&p)).norm();
                assert!(
                    moved <= bound + 1e-12,
                    "{}: moved {moved} > bound {bound}",
                    o.name
                );
            }
        }
    }
}

#[test]
fn certified_edges_have_no_collision_between_samples() {
    let w = ur5_world(&three_boxes());
    let mut cd = CollisionData::new(&w);
    let configs: Vec<_> = random_configs(400, 5)
        .into_iter()
        .filter(|q| !cd.in_collision(&w, q))
        .collect();
    let mut proven = 0;
    let mut rejected = 0;
    for pair in configs.chunks(2).filter(|p| p.len() == 2) {
        // Short edges, so that many are free.
        let qb = lerp(&pair[0], &pair[1], 0.15);
        let e = cd.check_edge(&w, &pair[0], &qb, EdgeMode::Certified);
        if e.free {
            proven += 1;
            for k in 0..=400 {
                let q = lerp(&pair[0], &qb, k as f64 / 400.0);
                assert!(
                    !cd.in_collision(&w, &q),
                    "certified edge collides at {}",
                    k as f64 / 400.0
                );
            }
        } else {
            rejected += 1;
            assert!(cd.in_collision(&w, &lerp(&pair[0], &qb, e.s)) || e.s > 0.0);
        }
    }
    assert!(
        proven > 20 && rejected > 5,
        "{proven} proven, {rejected} rejected"
    );
}

#[test]
fn a_thin_wall_between_samples_is_caught_only_by_the_certified_check() {
    // The pan joint sweeps the arm from -0.4 to 0.4 rad; sampled at 0.4 rad, only -0.4, 0 and
    // 0.4 are checked. A 2 mm plate stands across the forearm's path at pan = 0.2.
    let model = Arc::new(ftarm_model::builtin("ur5").unwrap());
    let arm = [0.0, -1.0, 1.0, -1.5, -1.57, 0.0];
    let bare = CollisionWorld::new(model.clone(), &[], &WorldOptions::default()).unwrap();
    let k = bare
        .objects
        .iter()
        .position(|o| o.owner == "forearm_link")
        .unwrap();
    let centre = cd_world_pose(&bare, &arm, k).translation;
    let rz = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), 0.2).into_inner();
    let plate = Obstacle {
        name: "plate".into(),
        shape: ShapeSpec::Box {
            half_extents: [0.05, 0.001, 0.05],
        },
        pose: Se3::new(rz, rz * centre),
        attenuation: None,
    };
    let w = CollisionWorld::new(model, &[plate], &WorldOptions::default()).unwrap();
    let mut cd = CollisionData::new(&w);
    let (mut qa, mut qb) = (arm, arm);
    qa[0] = -0.4;
    qb[0] = 0.4;
    let mut mid = arm;
    mid[0] = 0.2;
    assert!(
        cd.in_collision(&w, &mid),
        "the plate must stand in the forearm's way"
    );
    let sampled = cd.check_edge(&w, &qa, &qb, EdgeMode::Sampled { resolution: 0.4 });
    assert!(sampled.free, "0.4 rad sampling steps over the plate");
    assert_eq!(sampled.evaluations, 3);
    let fine = cd.check_edge(&w, &qa, &qb, EdgeMode::Sampled { resolution: 0.01 });
    assert!(!fine.free);
    let certified = cd.check_edge(&w, &qa, &qb, EdgeMode::Certified);
    assert!(!certified.free);
    assert_eq!(w.pair_names(certified.pair).1, "plate");
    assert!(cd.in_collision(&w, &lerp(&qa, &qb, certified.s)));
}

#[test]
fn disabled_pairs_and_padding() {
    let model = Arc::new(ftarm_model::builtin("ur5").unwrap());
    let keep_all = WorldOptions {
        never_collide_budget: 0,
        ..WorldOptions::default()
    };
    let full = CollisionWorld::new(model.clone(), &[], &keep_all).unwrap();
    let opts = WorldOptions {
        disabled_pairs: vec![("wrist_3_link".into(), "upper_arm_link".into())],
        never_collide_budget: 0,
        ..WorldOptions::default()
    };
    let fewer = CollisionWorld::new(model.clone(), &[], &opts).unwrap();
    assert_eq!(fewer.pairs.len(), full.pairs.len() - 2); // two upper-arm shapes
    let err = CollisionWorld::new(
        model.clone(),
        &[],
        &WorldOptions {
            disabled_pairs: vec![("wrist_3_link".into(), "no_such_link".into())],
            never_collide_budget: 0,
            ..WorldOptions::default()
        },
    )
    .err()
    .unwrap();
    assert!(
        err.to_string().contains("disabled_pairs[0]") && err.to_string().contains("no_such_link")
    );
    // Padding: a free configuration close to an obstacle collides once the padding exceeds
    // its clearance.
    let boxes = three_boxes();
    let w = ur5_world(&boxes);
    let mut cd = CollisionData::new(&w);
    let d = cd.clearance_capped(&w, &START, f64::INFINITY, true);
    assert!(d > 0.0);
    let padded = |padding: f64| {
        CollisionWorld::new(
            model.clone(),
            &boxes,
            &WorldOptions {
                padding,
                ..WorldOptions::default()
            },
        )
        .unwrap()
    };
    let (near, far) = (padded(d * 1.01), padded(d * 0.99));
    assert!(CollisionData::new(&near).in_collision(&near, &START));
    assert!(!CollisionData::new(&far).in_collision(&far, &START));
    // Robot-robot pairs take their own padding: the base and the upper arm lie 2.9 mm apart at
    // every configuration, so 3 mm of self padding is refused, naming them.
    let e = CollisionWorld::new(
        model.clone(),
        &[],
        &WorldOptions {
            self_padding: 0.003,
            ..WorldOptions::default()
        },
    )
    .err()
    .unwrap()
    .to_string();
    assert!(
        e.starts_with("self_padding: links 'base_link' and 'upper_arm_link'"),
        "{e}"
    );
}

#[test]
fn pairs_proven_never_to_collide_really_do_not() {
    let w = ur5_world(&three_boxes());
    assert!(!w.never_colliding.is_empty());
    let all = CollisionWorld::new(
        w.model.clone(),
        &three_boxes(),
        &WorldOptions {
            never_collide_budget: 0,
            ..WorldOptions::default()
        },
    )
    .unwrap();
    assert_eq!(all.pairs.len(), w.pairs.len() + w.never_colliding.len());
    // Sampled everywhere, a dropped pair keeps a positive distance.
    let mut cd = CollisionData::new(&all);
    for q in random_configs(3000, 21) {
        cd.update(&all, &q);
        for &(i, j) in &w.never_colliding {
            assert!(
                cd.pair_distance(&all, i, j) > 0.0,
                "{:?} collide at {q:?}",
                all.pair_names((i, j))
            );
        }
    }
    // And the answers of the two worlds agree.
    let mut cd2 = CollisionData::new(&w);
    for q in random_configs(500, 22) {
        assert_eq!(cd.in_collision(&all, &q), cd2.in_collision(&w, &q));
    }
}

#[test]
fn bad_shapes_are_errors_naming_the_field() {
    let model = Arc::new(ftarm_model::builtin("ur5").unwrap());
    let bad = Obstacle {
        name: "crate".into(),
        shape: ShapeSpec::Box {
            half_extents: [0.1, -0.2, 0.1],
        },
        pose: Se3::identity(),
        attenuation: None,
    };
    let e = CollisionWorld::new(model.clone(), &[bad], &WorldOptions::default())
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("obstacles[0]") && e.contains("half_extents[1]"),
        "{e}"
    );
    let flat = Obstacle {
        name: "flat".into(),
        shape: ShapeSpec::ConvexMesh {
            points: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        },
        pose: Se3::identity(),
        attenuation: None,
    };
    let e = CollisionWorld::new(model, &[flat], &WorldOptions::default())
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("degenerate"), "{e}");
}

#[test]
fn the_shipped_paper_scene_is_the_three_boxes() {
    let s = ftarm_plan::Scene::builtin("seed3boxes").unwrap();
    let expected = three_boxes();
    assert_eq!(s.obstacles.len(), 3);
    for (a, b) in s.obstacles.iter().zip(&expected) {
        assert_eq!(a.name, b.name);
        assert_eq!(a.shape, b.shape);
        assert!((a.pose.rotation - b.pose.rotation).amax() < 1e-15);
        assert_eq!(a.pose.translation, b.pose.translation);
    }
    assert_eq!(s.start.as_deref(), Some(&START[..]));
    assert_eq!(s.goal.as_deref(), Some(&GOAL[..]));
    assert!(
        ftarm_plan::Scene::builtin("nope")
            .unwrap_err()
            .to_string()
            .contains("seed3boxes")
    );
}

/// A small arm with a prismatic joint and a narrow-range revolute joint, with capsule links.
const SLIDER_URDF: &str = r#"<robot name="slider">
  <link name="base"><collision><geometry><box size="0.3 0.3 0.1"/></geometry></collision></link>
  <link name="turret"><collision><origin xyz="0 0 0.2"/><geometry><capsule radius="0.05" length="0.3"/></geometry></collision></link>
  <link name="carriage"><collision><origin xyz="0.2 0 0" rpy="0 1.5707963 0"/><geometry><capsule radius="0.04" length="0.4"/></geometry></collision></link>
  <link name="wrist"><collision><origin xyz="0 0 0.1"/><geometry><capsule radius="0.03" length="0.15"/></geometry></collision></link>
  <link name="finger"><collision><origin xyz="0 0 0.05"/><geometry><sphere radius="0.03"/></geometry></collision></link>
  <joint name="pan" type="revolute"><parent link="base"/><child link="turret"/><origin xyz="0 0 0.05"/><axis xyz="0 0 1"/><limit lower="-0.3" upper="0.3" effort="10" velocity="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="turret"/><child link="carriage"/><origin xyz="0 0 0.4"/><axis xyz="1 0 0"/><limit lower="-0.2" upper="0.6" effort="10" velocity="1"/></joint>
  <joint name="tilt" type="revolute"><parent link="carriage"/><child link="wrist"/><origin xyz="0.4 0 0"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="10" velocity="1"/></joint>
  <joint name="roll" type="revolute"><parent link="wrist"/><child link="finger"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
</robot>"#;

fn slider_configs(w: &CollisionWorld, n: usize, seed: u64) -> Vec<Vec<f64>> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let (lo, hi) = (w.model.lower_limits(), w.model.upper_limits());
    (0..n)
        .map(|_| {
            (0..lo.len())
                .map(|j| rng.random_range(lo[j]..hi[j]))
                .collect()
        })
        .collect()
}

#[test]
fn reach_bounds_hold_with_a_prismatic_joint() {
    let model = ftarm_model::model_from_urdf_str(
        SLIDER_URDF,
        "slider.urdf",
        &ftarm_model::MeshResolver::default(),
    )
    .unwrap();
    let w = CollisionWorld::new(Arc::new(model), &[], &WorldOptions::default()).unwrap();
    let configs = slider_configs(&w, 400, 51);
    assert_reach_bounds_hold(&w, &configs);
}

#[test]
fn never_collide_proofs_respect_each_joints_own_limits() {
    let model = ftarm_model::model_from_urdf_str(
        SLIDER_URDF,
        "slider.urdf",
        &ftarm_model::MeshResolver::default(),
    )
    .unwrap();
    let model = Arc::new(model);
    let w = CollisionWorld::new(model.clone(), &[], &WorldOptions::default()).unwrap();
    let all = CollisionWorld::new(
        model,
        &[],
        &WorldOptions {
            never_collide_budget: 0,
            ..WorldOptions::default()
        },
    )
    .unwrap();
    let mut cd = CollisionData::new(&all);
    let mut min_dropped = f64::INFINITY;
    for q in slider_configs(&all, 20_000, 53) {
        cd.update(&all, &q);
        for &(i, j) in &w.never_colliding {
            min_dropped = min_dropped.min(cd.pair_distance(&all, i, j));
        }
    }
    assert!(
        min_dropped > 0.0,
        "a pair proven never to collide came to {min_dropped}"
    );
    // The tilt joint swings the wrist into the carriage: that pair must stay checked.
    assert!(
        w.pairs
            .iter()
            .any(|&p| w.pair_names(p) == ("carriage".into(), "finger".into())
                || w.pair_names(p) == ("turret".into(), "wrist".into())
                || w.pair_names(p) == ("turret".into(), "finger".into()))
    );
}

#[test]
fn gjk_lower_bound_is_below_the_distance_and_within_its_tolerance() {
    use ftarm_plan::collision::narrow::{gjk_lower_bound, gjk_lower_bound_from};
    use parry3d_f64::math::{Pose, Vector};
    use parry3d_f64::shape::{Capsule, Cuboid, Cylinder, SupportMap};
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let cylinder = Cylinder::new(0.025, 0.04);
    let cuboid = Cuboid::new(Vector::new(0.2, 0.05, 0.1));
    let capsule = Capsule::new_y(0.2, 0.05);
    let others: [&dyn SupportMap; 2] = [&cuboid, &capsule];
    let (mut near, mut far) = (0, 0);
    for k in 0..2000 {
        let other = others[k % 2];
        let t = Vector::new(
            rng.random_range(-0.4..0.4),
            rng.random_range(-0.4..0.4),
            rng.random_range(-0.4..0.4),
        );
        let axis = Vector::new(
            rng.random_range(-3.0..3.0),
            rng.random_range(-3.0..3.0),
            rng.random_range(-3.0..3.0),
        );
        let pos12 = Pose::new(t, axis);
        // parry's GJK to machine precision, the reference.
        let exact =
            parry3d_f64::query::details::distance_support_map_support_map(&pos12, &cylinder, other);
        let threshold = 0.05;
        let lb = gjk_lower_bound(&pos12, &cylinder, other, threshold);
        assert!(lb <= exact + 1e-9, "bound {lb} above the distance {exact}");
        if exact <= threshold {
            near += 1;
            assert!(
                lb >= exact * (1.0 - 1e-3) - 2e-9,
                "bound {lb} too loose for {exact}"
            );
        } else {
            far += 1;
            assert!(lb > threshold || lb >= exact * (1.0 - 1e-3) - 2e-9);
        }
        // A start from an arbitrary direction changes the work, not the guarantee.
        let (lb2, _) = gjk_lower_bound_from(&pos12, &cylinder, other, threshold, Some(-t));
        assert!(lb2 <= exact + 1e-9);
    }
    assert!(near > 100 && far > 100, "{near} near, {far} far");
}

#[test]
fn climbing_hull_support_points_are_the_scans_and_do_not_depend_on_the_start() {
    use ftarm_plan::collision::hull::ClimbingHull;
    use parry3d_f64::math::Vector;
    use parry3d_f64::shape::{ConvexPolyhedron, SupportMap};
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut cloud: Vec<Vector> = (0..400)
        .map(|_| {
            Vector::new(
                rng.random_range(-0.1..0.1),
                rng.random_range(-0.05..0.05),
                rng.random_range(-0.2..0.2),
            )
        })
        .collect();
    // A cube's corners too: directions along the axes tie on its faces.
    for k in 0..8 {
        let s = |b: usize| if k & b != 0 { 0.3 } else { -0.3 };
        cloud.push(Vector::new(s(1), s(2), s(4)));
    }
    let hull = ConvexPolyhedron::from_convex_hull(&cloud).unwrap();
    let climbing = ClimbingHull::new(&hull);
    let scan = |d: Vector| {
        hull.points()
            .iter()
            .map(|p| p.dot(d))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let mut dirs: Vec<Vector> = (0..5000)
        .map(|_| {
            Vector::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
        })
        .collect();
    dirs.extend([Vector::X, -Vector::Y, Vector::Z, Vector::new(1.0, 1.0, 0.0)]);
    let mut answers = Vec::new();
    for d in &dirs {
        let p = climbing.local_support_point(*d);
        assert!((p.dot(*d) - scan(*d)).abs() <= 1e-12, "{d:?}");
        answers.push(climbing.support_vertex(*d));
    }
    // The same directions in reverse order (every walk starting elsewhere): the same vertices.
    for (d, a) in dirs.iter().zip(&answers).rev() {
        assert_eq!(climbing.support_vertex(*d), *a);
    }
}

#[test]
fn the_pan_joint_cannot_bring_anything_nearer_the_base_cylinder_it_turns_inside() {
    // The base's cylinder is coaxial with the pan axis: turning the pan rotates the rest of
    // the arm about that axis, so the pan's share of a base pair's rate bound is 0, while the
    // pairs of the arm with the boxes keep theirs. Edges that mostly turn the pan, certified
    // on those bounds, have no collision between dense samples.
    let w = ur5_world(&three_boxes());
    let (mut base, mut boxes) = (0, 0);
    for (p, &(a, b)) in w.pairs.iter().enumerate() {
        let pan_rate = w.reach_of_pair(p)[0];
        if w.objects[a].owner == "base_link" || w.objects[b].owner == "base_link" {
            assert_eq!(
                pan_rate, 0.0,
                "{} - {}",
                w.objects[a].name, w.objects[b].name
            );
            base += 1;
        } else if !w.objects[b].is_robot && w.objects[a].owner == "upper_arm_link" {
            assert!(
                pan_rate > 0.1,
                "{} - {}",
                w.objects[a].name,
                w.objects[b].name
            );
            boxes += 1;
        }
    }
    assert!(
        base >= 3 && boxes >= 3,
        "{base} base pairs, {boxes} box pairs"
    );
    let mut cd = CollisionData::new(&w);
    let configs = random_configs(600, 11);
    let (mut proven, mut rejected) = (0, 0);
    for (k, qa) in configs.iter().enumerate() {
        if cd.in_collision(&w, qa) {
            continue;
        }
        let other = &configs[(k + 1) % configs.len()];
        let mut qb = *qa;
        qb[0] += 0.5 * other[0];
        for j in 1..6 {
            qb[j] += 0.03 * other[j];
        }
        if cd.check_edge(&w, qa, &qb, EdgeMode::Certified).free {
            proven += 1;
            for s in 0..=1000 {
                let q = lerp(qa, &qb, s as f64 / 1000.0);
                assert!(
                    !cd.in_collision(&w, &q),
                    "certified edge {k} collides at {s}/1000"
                );
            }
        } else {
            rejected += 1;
        }
    }
    assert!(
        proven > 50 && rejected > 5,
        "{proven} proven, {rejected} rejected"
    );
}

#[test]
fn a_paths_free_balls_prove_only_free_edges() {
    // Random walks of 0.05 rad steps from free configurations among the three boxes: many run
    // into a box, many stay clear, and most edges lie in the ball of an earlier one.
    use rand::{Rng, SeedableRng};
    let w = ur5_world(&three_boxes());
    let mut cd = CollisionData::new(&w);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(31);
    let (mut blocked, mut clear, mut fewer) = (0, 0, 0);
    let mut total = (0, 0);
    for q0 in random_configs(300, 32) {
        if cd.in_collision(&w, &q0) {
            continue;
        }
        let dir: Vec<f64> = (0..6).map(|_| rng.random_range(-1.0..1.0)).collect();
        let norm = dir.iter().map(|d| d * d).sum::<f64>().sqrt();
        let mut path = vec![q0.to_vec()];
        for _ in 0..30 {
            let last = path.last().unwrap();
            let next: Vec<f64> = last
                .iter()
                .zip(&dir)
                .map(|(q, d)| q + 0.05 * d / norm + rng.random_range(-0.01..0.01))
                .collect();
            path.push(next);
        }
        let along = cd.first_blocked_edge(&w, &path, EdgeMode::Certified);
        let (mut each, mut each_evaluations) = (None, 0);
        for (k, e) in path.windows(2).enumerate() {
            let check = cd.check_edge(&w, &e[0], &e[1], EdgeMode::Certified);
            each_evaluations += check.evaluations;
            if !check.free {
                each = Some(k);
                break;
            }
        }
        // Never earlier than edge by edge, and everything before the block really is free.
        let end = along.blocked.unwrap_or(path.len() - 1);
        assert!(each.unwrap_or(path.len() - 1) <= end);
        for e in &path.windows(2).collect::<Vec<_>>()[..end] {
            for k in 0..=40 {
                assert!(
                    !cd.in_collision(&w, &lerp(&e[0], &e[1], k as f64 / 40.0)),
                    "an edge the balls passed collides"
                );
            }
        }
        if along.blocked.is_some() {
            blocked += 1;
        } else {
            clear += 1;
        }
        fewer += usize::from(along.evaluations < each_evaluations);
        assert!(along.evaluations <= each_evaluations);
        total.0 += along.evaluations;
        total.1 += each_evaluations;
    }
    assert!(
        blocked > 20 && clear > 20,
        "{blocked} blocked, {clear} clear"
    );
    // Balls that were never used would pass everything above.
    assert!(
        fewer > clear / 3 && total.0 * 20 < total.1 * 19,
        "the balls saved work on {fewer} paths, {} of {} evaluations",
        total.1 - total.0,
        total.1
    );
}

#[test]
fn hull_obstacles_collide_exactly_where_their_distance_is_zero() {
    // Two convex hulls in the arm's reach (an elongated rock and a flat slab, each a random
    // cloud): the enclosing-capsule test that runs before GJK never calls a colliding
    // configuration free, nor a free one colliding, and the clearance it orders is exact.
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut cloud = |scale: [f64; 3]| -> Vec<[f64; 3]> {
        (0..60)
            .map(|_| std::array::from_fn(|k| scale[k] * rng.random_range(-1.0..1.0)))
            .collect()
    };
    let hull = |name: &str, points: Vec<[f64; 3]>, at: [f64; 3], yaw: f64| Obstacle {
        name: name.into(),
        shape: ShapeSpec::ConvexMesh { points },
        pose: Se3::new(
            *nalgebra::Rotation3::from_euler_angles(0.3, 0.0, yaw).matrix(),
            Vector3::from(at),
        ),
        attenuation: None,
    };
    let obstacles = vec![
        hull("rock", cloud([0.25, 0.06, 0.08]), [0.45, 0.15, 0.3], 0.7),
        hull("slab", cloud([0.2, 0.2, 0.03]), [-0.1, -0.45, 0.2], -0.4),
    ];
    let w = ur5_world(&obstacles);
    let mut cd = CollisionData::new(&w);
    let (mut hits, mut free) = (0, 0);
    for q in random_configs(3000, 23) {
        let colliding = cd.in_collision(&w, &q);
        let c = cd.clearance(&w, &q);
        // Padding 0: colliding exactly where the closest pair's signed distance is <= 0.
        assert_eq!(colliding, c.distance <= 0.0, "{q:?}: clearance {c:?}");
        // The capped clearance (pairs by their bounds, GJK within 0.1% from below) is the
        // exact one, capped.
        let capped = cd.clearance_capped(&w, &q, 0.2, false);
        let exact = c.distance.clamp(0.0, 0.2);
        assert!(
            capped <= exact + 1e-12 && capped >= exact * (1.0 - 1e-3) - 1e-9,
            "{q:?}: capped {capped}, exact {exact}"
        );
        if colliding {
            hits += 1;
        } else {
            free += 1;
        }
    }
    assert!(hits > 100 && free > 100, "{hits} colliding, {free} free");
}

#[test]
fn a_one_joint_move_from_a_free_configuration_is_checked_as_in_full() {
    // `in_collision_after_move` checks only the pairs the moved joint moves relative to each
    // other; from a free configuration its answer must be `in_collision`'s, for every joint
    // (the base's pan moves all the arm against the boxes, the last wrist only the tool end).
    let w = ur5_world(&three_boxes());
    let mut cd = CollisionData::new(&w);
    let configs = random_configs(1500, 31);
    let (mut agree_hit, mut agree_free) = (0, 0);
    for (k, qa) in configs.iter().enumerate() {
        if cd.in_collision(&w, qa) {
            continue;
        }
        for j in 0..6 {
            let mut qb = *qa;
            qb[j] += 0.4 * configs[(k + 7 * j + 1) % configs.len()][j];
            let full = cd.in_collision(&w, &qb);
            assert_eq!(
                cd.in_collision_after_move(&w, &qb, j),
                full,
                "config {k}, joint {j}"
            );
            if full {
                agree_hit += 1;
            } else {
                agree_free += 1;
            }
        }
    }
    assert!(
        agree_hit > 100 && agree_free > 100,
        "{agree_hit} colliding, {agree_free} free"
    );
    // A joint index past the arm's is no promise: the whole check runs.
    let q = configs.iter().find(|q| cd.in_collision(&w, *q)).unwrap();
    assert!(cd.in_collision_after_move(&w, q, 6));
    assert!(cd.in_collision_after_move(&w, q, usize::MAX));
}

#[test]
fn an_edge_with_one_joint_changed_is_certified_only_where_it_is_free() {
    // `check_edge_after_move` certifies only the pairs the changed joint moves, on the promise
    // that the edge differs from a free one in that joint alone. Two such edges per case: a
    // free edge with one joint's motion replaced (as partial shortcuts and the refinement make
    // them), and a one-joint step from a free configuration (a lattice edge). Wherever it says
    // free, no configuration along the edge collides (dense samples); it finds a real
    // collision wherever the samples do; and it agrees with the full check almost always.
    let w = ur5_world(&three_boxes());
    let mut cd = CollisionData::new(&w);
    let configs: Vec<_> = random_configs(3000, 41)
        .into_iter()
        .filter(|q| !cd.in_collision(&w, q))
        .collect();
    let (mut free, mut blocked, mut disagree) = (0, 0, 0);
    let mut check = |cd: &mut CollisionData, qa: &[f64], qb: &[f64], j: usize| {
        let moved = cd.check_edge_after_move(&w, qa, qb, EdgeMode::Certified, j);
        let hit = (0..=200).any(|k| cd.in_collision(&w, &lerp(qa, qb, k as f64 / 200.0)));
        assert!(
            !(moved.free && hit),
            "{qa:?} -> {qb:?}, joint {j}: free but collides"
        );
        if cd.check_edge(&w, qa, qb, EdgeMode::Certified).free != moved.free {
            disagree += 1;
        }
        if moved.free {
            free += 1;
        } else {
            blocked += 1;
        }
    };
    for (k, pair) in configs.chunks(2).filter(|p| p.len() == 2).enumerate() {
        let (qa, qb) = (pair[0].to_vec(), lerp(&pair[0], &pair[1], 0.1));
        let j = k % 6;
        if cd.check_edge(&w, &qa, &qb, EdgeMode::Certified).free {
            let (mut ra, mut rb) = (qa.clone(), qb.clone());
            ra[j] += 1.2 * (pair[1][j] - pair[0][j]).sin();
            rb[j] -= 1.2 * (pair[1][(j + 1) % 6]).cos();
            check(&mut cd, &ra, &rb, j);
        }
        let mut step = qa.clone();
        step[j] += 0.8 * (pair[1][j] - qa[j]);
        check(&mut cd, &qa, &step, j);
    }
    assert!(
        free > 200 && blocked > 100,
        "{free} free, {blocked} blocked"
    );
    assert!(
        disagree * 50 < free + blocked,
        "{disagree} disagree with the full check"
    );
}

/// Over a piece of an edge, no point of a link turns about a joint's axis faster than the
/// piece's reach bound (`CollisionWorld::piece_reach`, from where the arm is at the piece's
/// middle) allows, anywhere in the piece; and the bound is tighter than the reach that holds
/// for every configuration, or the certified check would gain nothing from it.
#[test]
fn no_point_turns_faster_than_its_piece_reach_bound() {
    use ftarm_model::joint::JointKind;
    let w = ur5_world(&[]);
    let dof = w.model.dof();
    let dirs: Vec<parry3d_f64::math::Vector> = random_configs(20, 12)
        .iter()
        .map(|v| parry3d_f64::math::Vector::new(v[0], v[1], v[2]).normalize())
        .collect();
    let mut middle = ftarm_model::Data::new(&w.model);
    let mut at = ftarm_model::Data::new(&w.model);
    let mut speeds = Vec::new();
    let (mut checked, mut tighter, mut bounds) = (0, 0, 0);
    let configs = random_configs(120, 21);
    for pair in configs.chunks(2) {
        let qa = pair[0].to_vec();
        let qb = lerp(&pair[0], &pair[1], 0.4);
        let dq: Vec<f64> = qa.iter().zip(&qb).map(|(a, b)| (b - a).abs()).collect();
        for (s0, half) in [(0.5, 0.5), (0.3, 0.1), (0.8, 0.02)] {
            ftarm_model::forward_kinematics(&w.model, &mut middle, &lerp(&qa, &qb, s0));
            speeds.resize(w.objects.len() * dof, 0.0);
            for k in 0..w.objects.len() {
                w.piece_reach(k, &middle, &dq, half, &mut speeds[k * dof..(k + 1) * dof]);
            }
            for u in [-1.0, -0.5, 0.0, 0.5, 1.0] {
                let q = lerp(&qa, &qb, s0 + u * half);
                ftarm_model::forward_kinematics(&w.model, &mut at, &q);
                for (k, o) in w.objects.iter().enumerate() {
                    if o.joint == 0 {
                        continue;
                    }
                    let pose = at.o_m_i[o.joint].compose(&o.local);
                    let support = o.shape.as_support_map().unwrap();
                    let mut j = o.joint;
                    while j > 0 {
                        if let JointKind::Revolute(axis) = &w.model.kinds[j] {
                            let bound = speeds[k * dof + j - 1];
                            if u == 0.0 {
                                bounds += 1;
                                tighter += (bound < w.reach_of_object(k)[j - 1] - 1e-9) as usize;
                            }
                            let m = &at.o_m_i[j];
                            let a = m.rotation * axis.vector();
                            for d in &dirs {
                                let p = pose.act_point(
                                    &ftarm_plan::collision::convert::vec_from_parry(
                                        support.local_support_point(*d),
                                    ),
                                );
                                let speed = (p - m.translation).cross(&a).norm();
                                assert!(
                                    speed <= bound + 1e-12,
                                    "{} about joint {j}: {speed} > {bound}",
                                    o.name
                                );
                                checked += 1;
                            }
                        }
                        j = w.model.parents[j];
                    }
                }
            }
        }
    }
    assert!(checked > 10_000, "{checked}");
    assert!(tighter * 2 > bounds, "tighter in {tighter} of {bounds}");
}
