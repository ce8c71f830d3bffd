//! Run a scenario (a built-in name or a TOML file) under the supervisor and print its events.

use ftarm_system::Scenario;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arg = std::env::args().nth(1).unwrap_or_else(|| "hotcell".into());
    let s = if arg.ends_with(".toml") {
        Scenario::from_file(std::path::Path::new(&arg))?
    } else {
        Scenario::builtin(&arg)?
    };
    let t = std::time::Instant::now();
    let r = ftarm_system::run(&s, &arg)?;
    for e in &r.events {
        println!(
            "{:8.3} s  {:<13} {:<20} {}",
            e.t,
            format!("{:?}", e.kind),
            e.joint.clone().unwrap_or_default(),
            e.detail
        );
    }
    println!(
        "{:?} {}: {:.3} mm, {:.4} rad; {} ticks in {:.2} s",
        r.status,
        r.reason,
        1e3 * r.position_error,
        r.rotation_error,
        r.sim.t.len(),
        t.elapsed().as_secs_f64()
    );
    if let Ok(j) = std::env::var("FTARM_TRACE_JOINT") {
        let j: usize = j.parse()?;
        for k in (0..r.sim.t.len()).step_by(20) {
            println!(
                "{:.3} q {:.5} ref {:.5} y {:.5}",
                r.sim.t[k], r.sim.q[k][j], r.sim.q_ref[k][j], r.sim.q_measured[k][j]
            );
        }
    }
    Ok(())
}
