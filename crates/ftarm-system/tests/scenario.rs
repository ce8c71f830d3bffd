//! The scenario schema: TOML in and out, defaults, and errors that name the field's path.

use ftarm_control::SwitchingOptions;
use ftarm_system::Scenario;
use ftarm_system::scenario::{ControllerSpec, FaultKindName, JointRef, PlannerSpec, SmoothingSpec};
use std::path::Path;

const FULL: &str = r#"
name = "three boxes under faults"
description = "every section given"

[robot]
builtin = "ur5"

[scene]
builtin = "seed3boxes"
sources = [{ name = "drum", position = [0.4, 0.0, 0.5], dose_rate_at_1m = 2.0 }]
obstacles = [{ name = "pillar", type = "cylinder", radius = 0.05, length = 1.0, position = [-0.6, 0.5, 0.5] }]

[task]
start = [-1.2, -1.2, 1.5, -1.87, -1.57, 0.0]
goal = [1.2, -1.2, 1.5, -1.87, -1.57, 0.0]

[planner.iastar]
weights = [0.3, 0.0, 0.7]
inflation = 10.0
edge_mode = { sampled = { resolution = 0.01 } }

[smoothing.tool]
spacing = 0.01

[retiming]
velocity_scale = 0.5

[controller.smc]
lambda = [20.0, 20.0, 20.0, 10.0, 10.0, 10.0]
k = 8.0
switching = { super_twisting = { k1 = 15.0, k2 = 300.0 } }

[simulation]
dt = 0.002
integrator = "euler"
payload = 1.0
encoder_noise = 1e-4
seed = 7

[[faults]]
kind = "additive"
joint = "shoulder_lift_joint"
onset = 1.0
magnitude = 20.0

[[faults]]
kind = "sensor"
joint = 3
onset = 2.0
profile = "intermittent"
period = 0.2
alpha = 0.05
beta = 0.01
"#;

fn load(text: &str) -> ftarm_system::Result<Scenario> {
    Scenario::from_toml_str(text, "test.toml", Path::new("."))
}

fn error(text: &str) -> String {
    load(text).unwrap_err().to_string()
}

#[test]
fn a_full_scenario_reads_and_writes_itself_back_equal() {
    let s = load(FULL).unwrap();
    match &s.planner {
        PlannerSpec::Iastar(o) => {
            assert_eq!(o.weights, [0.3, 0.0, 0.7]);
            assert_eq!(o.inflation, 10.0);
            // Not given: the planner's own default.
            assert_eq!(o.resolution, ftarm_plan::AStarOptions::default().resolution);
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(&s.smoothing, SmoothingSpec::Tool(o) if o.spacing == 0.01));
    match &s.controller {
        ControllerSpec::Smc(o) => {
            assert_eq!(o.lambda.for_joints("lambda", 6).unwrap()[3], 10.0);
            assert_eq!(o.k.for_joints("k", 6).unwrap(), vec![8.0; 6]);
            assert!(matches!(
                o.switching,
                SwitchingOptions::SuperTwisting { .. }
            ));
            // Not given: the controller's own default.
            assert_eq!(o.phi, ftarm_control::SmcOptions::default().phi);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        s.simulation.integrator,
        ftarm_control::Integrator::SemiImplicitEuler
    );
    assert_eq!(
        s.faults[0].joint,
        JointRef::Name("shoulder_lift_joint".into())
    );
    assert_eq!(s.faults[1].kind, FaultKindName::Sensor);
    let text = s.to_toml_string();
    assert_eq!(load(&text).unwrap(), s, "{text}");
    // The default scenario too.
    let d = Scenario::default();
    assert_eq!(load(&d.to_toml_string()).unwrap(), d);
    assert_eq!(load("").unwrap(), d);
}

#[test]
fn what_it_names_loads() {
    let s = load(FULL).unwrap();
    let model = s.robot.load(&s.base_dir).unwrap();
    assert_eq!(model.dof(), 6);
    let scene = s.scene.load("test.toml", &s.base_dir).unwrap();
    assert_eq!(scene.obstacles.len(), 4);
    assert_eq!(scene.sources[0].name, "drum");
    let faults: Vec<_> = s
        .faults
        .iter()
        .enumerate()
        .map(|(k, f)| {
            f.to_fault(&model, "test.toml", &format!("faults[{k}]"))
                .unwrap()
        })
        .collect();
    assert_eq!(faults[0].joint, 1);
    assert!(matches!(
        faults[1].profile,
        ftarm_control::Profile::Intermittent { period, duty } if period == 0.2 && duty == 0.5
    ));
}

#[test]
fn unknown_keys_and_wrong_types_name_the_path() {
    let cases = [
        (
            "plannner = 1",
            "test.toml: plannner: unknown field `plannner`, expected one of `name`",
        ),
        (
            "[planner.iastar]\nwieghts = [1, 0, 0]",
            "planner.iastar.wieghts: unknown field `wieghts`, expected one of `weights`",
        ),
        (
            "[planner.iastar]\nweights = [1, 0, \"x\"]",
            "planner.iastar.weights[2]: invalid type",
        ),
        ("[planner.dijkstra]", "planner: unknown variant `dijkstra`"),
        (
            "[robot]\nbuiltin = 5",
            "robot.builtin: invalid type: integer `5`, expected a string",
        ),
        (
            "[simulation]\nintegrator = \"leapfrog\"",
            "simulation.integrator: unknown variant `leapfrog`",
        ),
        (
            "[[faults]]\nkind = \"additive\"\njoint = 1\nonest = 1.0\nmagnitude = 2.0",
            "faults[0].onest: unknown field `onest`",
        ),
        (
            "[[faults]]\nkind = \"additive\"\njoint = 1\nrho = 0.5\nmagnitude = 2.0",
            "faults[0].rho: not a value of a 'additive' fault with a 'step' profile",
        ),
        (
            "[[faults]]\nkind = \"effectiveness\"\njoint = 1",
            "faults[0].rho: missing",
        ),
        (
            "[[faults]]\nkind = \"melted\"\njoint = 1",
            "faults[0].kind: unknown variant `melted`",
        ),
        (
            "[robot]\nbuiltin = \"ur5\"\nurdf = \"x.urdf\"",
            "robot.urdf: give builtin or urdf, not both",
        ),
        ("name = \"a\"\nname = \"b\"", "line 2"),
        (
            "[controller.ntsm]\neta1 = \"high\"",
            "controller.ntsm.eta1: data did not match any variant",
        ),
        ("[controller.fuzzy]", "controller: unknown variant `fuzzy`"),
    ];
    let wrong: Vec<String> = cases
        .iter()
        .filter_map(|(text, expected)| {
            let e = error(text);
            (!e.contains(expected))
                .then(|| format!("{text:?}:\n  got      {e}\n  expected {expected}"))
        })
        .collect();
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn inline_scene_entries_are_checked_as_scene_files_are() {
    let s = load("[scene]\nobstacles = [{ type = \"sphere\", radius = nan }]").unwrap();
    let e = s
        .scene
        .load("test.toml", &s.base_dir)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("test.toml: scene.obstacles[0].radius: "),
        "{e}"
    );
    let s = load("[scene]\nbuiltin = \"seed3boxes\"\nobstacles = [{ name = \"box_small_0.20\", size = [1, 1, 1] }]").unwrap();
    let e = s
        .scene
        .load("test.toml", &s.base_dir)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("scene.obstacles[0].name") && e.contains("already an obstacle"),
        "{e}"
    );
}

#[test]
fn a_fault_on_a_joint_the_robot_lacks_is_named() {
    let s = load("[[faults]]\nkind = \"locked\"\njoint = \"wrist_9\"").unwrap();
    let model = s.robot.load(&s.base_dir).unwrap();
    let e = s.faults[0]
        .to_fault(&model, "test.toml", "faults[0]")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("test.toml: faults[0].joint: no joint 'wrist_9'"),
        "{e}"
    );
    let s = load("[[faults]]\nkind = \"effectiveness\"\njoint = 9\nrho = 0.5").unwrap();
    let e = s.faults[0]
        .to_fault(&model, "test.toml", "faults[0]")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("test.toml: faults[0].joint: 9 is not a joint"),
        "{e}"
    );
}

#[test]
fn scenario_files_that_cannot_be_read_are_named() {
    let dir = std::env::temp_dir().join(format!("ftarm-scenario-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("missing.toml");
    let e = Scenario::from_file(&missing).unwrap_err().to_string();
    assert!(
        e.starts_with("cannot read") && e.contains("missing.toml"),
        "{e}"
    );
    let binary = dir.join("binary.toml");
    std::fs::write(&binary, [0xff, 0xfe, 0x00, 0x41]).unwrap();
    let e = Scenario::from_file(&binary).unwrap_err().to_string();
    assert!(e.contains("not UTF-8"), "{e}");
    let good = dir.join("good.toml");
    std::fs::write(&good, "[planner.rrt]\nseed = 3\n").unwrap();
    let s = Scenario::from_file(&good).unwrap();
    assert_eq!(s.base_dir, dir);
    assert_eq!(s.planner.name(), "rrt");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// TOML has `nan` and `inf`: a goal pose with one is refused at its field, not solved.
#[test]
fn a_goal_pose_that_is_not_finite_is_refused() {
    for (pose, at) in [
        (
            "xyz = [0.4, 0.0, 0.6], rpy = [nan, 0.0, 0.0]",
            "task.goal_pose.rpy[0]",
        ),
        (
            "xyz = [0.4, inf, 0.6], rpy = [0.0, 0.0, 0.0]",
            "task.goal_pose.xyz[1]",
        ),
    ] {
        let text = format!("[task]\ngoal_pose = {{ {pose} }}\n");
        let e = Scenario::from_toml_str(&text, "t.toml", Path::new("."))
            .unwrap_err()
            .to_string();
        assert!(e.contains(at) && e.contains("finite"), "{e}");
    }
}
