//! Bad URDFs are clear errors naming the file and element.

use ftarm_model::*;
use std::path::PathBuf;

fn load(xml: &str) -> Result<Model> {
    model_from_urdf_str(xml, "test.urdf", &MeshResolver::default())
}

#[test]
fn malformed_xml_names_the_source() {
    let e = load("<robot name='x'><link name='a'>")
        .unwrap_err()
        .to_string();
    assert!(e.contains("test.urdf"), "{e}");
}

#[test]
fn missing_link_names_the_joint() {
    let e = load(r#"<robot name="x"><link name="a"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("joint 'j'") && e.contains("child link 'b'"),
        "{e}"
    );
}

#[test]
fn unsupported_joint_type_is_named() {
    let e = load(r#"<robot name="x"><link name="a"/><link name="b"/><joint name="float" type="floating"><parent link="a"/><child link="b"/></joint></robot>"#)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("joint 'float'") && e.contains("not supported"),
        "{e}"
    );
}

#[test]
fn two_roots_is_an_error() {
    let e = load(r#"<robot name="x"><link name="a"/><link name="b"/></robot>"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("more than one root"), "{e}");
}

#[test]
fn zero_axis_and_negative_mass_are_rejected() {
    let e = load(r#"<robot name="x"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("joint 'j'") && e.contains("axis"), "{e}");
    let e = load(r#"<robot name="x"><link name="a"><inertial><mass value="-1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("link 'a'") && e.contains("negative"), "{e}");
}

#[test]
fn missing_mesh_names_link_and_path() {
    let xml = r#"<robot name="x"><link name="shell"><collision><geometry><mesh filename="package://pkg/meshes/shell.stl"/></geometry></collision></link></robot>"#;
    let r = MeshResolver {
        package_dirs: vec![PathBuf::from("/nonexistent")],
        base_dir: None,
    };
    let e = model_from_urdf_str(xml, "m.urdf", &r)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("link 'shell'") && e.contains("package://pkg/meshes/shell.stl"),
        "{e}"
    );
}

#[test]
fn meshes_resolve_through_package_dirs_and_relative_paths() {
    let dir = std::env::temp_dir().join(format!("ftarm-mesh-test-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("pkg/meshes")).unwrap();
    std::fs::write(dir.join("pkg/meshes/a.stl"), b"solid a\nendsolid a\n").unwrap();
    let xml = r#"<robot name="x"><link name="l"><visual><geometry><mesh filename="package://pkg/meshes/a.stl"/></geometry></visual><collision><geometry><mesh filename="meshes/a.stl" scale="2 2 2"/></geometry></collision></link></robot>"#;
    let r = MeshResolver {
        package_dirs: vec![dir.clone()],
        base_dir: Some(dir.join("pkg")),
    };
    let m = model_from_urdf_str(xml, "m.urdf", &r).unwrap();
    assert_eq!(m.visuals.len(), 1);
    match &m.collisions[0].shape {
        geometry::Shape::Mesh { path, scale } => {
            assert_eq!(path, &dir.join("pkg/meshes/a.stl"));
            assert_eq!(scale, &[2.0; 3]);
        }
        s => panic!("{s:?}"),
    }
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn unreadable_file_names_the_path() {
    let e = model_from_urdf_file(std::path::Path::new("/no/such/robot.urdf"), &[])
        .unwrap_err()
        .to_string();
    assert!(e.contains("/no/such/robot.urdf"), "{e}");
}

#[test]
fn unknown_builtin_lists_the_available_ones() {
    let e = builtin("ur10").unwrap_err().to_string();
    assert!(e.contains("ur10") && e.contains("ur5"), "{e}");
}

#[test]
fn deep_chains_load_without_overflowing_the_stack() {
    let mut xml = String::from(r#"<robot name="deep"><link name="l0"/>"#);
    for i in 1..=5000 {
        let kind = if i % 2 == 0 { "fixed" } else { "revolute" };
        xml.push_str(&format!(
            r#"<link name="l{i}"/><joint name="j{i}" type="{kind}"><parent link="l{}"/><child link="l{i}"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#,
            i - 1
        ));
    }
    xml.push_str("</robot>");
    let m = load(&xml).unwrap();
    assert_eq!(m.dof(), 2500);
    assert_eq!(m.parents[2500], 2499);
}

#[test]
fn links_cut_off_from_the_root_are_an_error() {
    let xml = r#"<robot name="x"><link name="r"/><link name="a"/><link name="b"/>
      <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
      <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint></robot>"#;
    let e = load(xml).unwrap_err().to_string();
    assert!(e.contains("not connected to the root"), "{e}");
}

fn one_link(ixx: f64, iyy: f64, izz: f64, ixy: f64) -> String {
    format!(
        r#"<robot name="x"><link name="a"/><link name="arm"><inertial><mass value="1"/>
        <inertia ixx="{ixx}" ixy="{ixy}" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial></link>
        <joint name="j" type="revolute"><parent link="a"/><child link="arm"/><axis xyz="0 0 1"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"#
    )
}

#[test]
fn inertias_no_body_has_are_refused_or_warned_of() {
    // A negative principal moment, and a positive diagonal that is still not semi-definite.
    for xml in [one_link(-0.1, 0.1, 0.1, 0.0), one_link(0.1, 0.1, 0.1, 0.2)] {
        let e = load(&xml).unwrap_err().to_string();
        assert!(
            e.contains("link 'arm' inertial") && e.contains("not positive semi-definite"),
            "{e}"
        );
    }
    let odd = load(&one_link(0.01, 0.01, 0.05, 0.0)).unwrap();
    assert_eq!(odd.warnings.len(), 1);
    assert!(
        odd.warnings[0].starts_with("link 'arm'"),
        "{:?}",
        odd.warnings
    );
    assert!(
        load(&one_link(0.01, 0.01, 0.019, 0.0))
            .unwrap()
            .warnings
            .is_empty()
    );
    assert!(builtin("ur5").unwrap().warnings.is_empty());
}

#[test]
fn geometry_beyond_the_length_bound_is_refused() {
    let xml = r#"<robot name="x"><link name="a"><collision><geometry><box size="1 1e200 1"/></geometry></collision></link></robot>"#;
    let e = load(xml).unwrap_err().to_string();
    assert!(
        e.contains("link 'a' geometry") && e.contains("1000 m"),
        "{e}"
    );
}

#[test]
fn reduced_refuses_repeats_positions_outside_the_limits_and_locking_everything() {
    let m = builtin("ur5").unwrap();
    let q = [0.3, -1.2, 1.5, -1.9, -1.57, 0.4];
    let e = m.reduced(&[3, 3], &q).unwrap_err().to_string();
    assert!(
        e.starts_with("locked[1]: joint 'elbow_joint' is named twice"),
        "{e}"
    );
    let mut far = q;
    far[2] = 4.0;
    let e = m.reduced(&[3], &far).unwrap_err().to_string();
    assert!(
        e.starts_with("q_ref[2]: joint 'elbow_joint' would be locked at 4"),
        "{e}"
    );
    let e = m.reduced(&[1, 2, 3, 4, 5, 6], &q).unwrap_err().to_string();
    assert!(e.starts_with("locked: every joint would be locked"), "{e}");
    assert_eq!(m.reduced(&[3], &q).unwrap().dof(), 5);
}
