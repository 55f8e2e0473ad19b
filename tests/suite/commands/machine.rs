//! The machine's roofline limits (`pddo bench --machine`): the triad and the FMA chains run and
//! give rates a computer can have; the table prints one row per thread count.

use pddo_cli::commands::machine::{limits, table};

#[test]
fn the_triad_and_the_fma_chains_give_finite_rates_per_thread_count() {
    // small arrays and few rounds: what is checked is that both kernels ran, not the rates
    let measured = limits(&[1, 2], 2, 0.01).expect("pools of 1 and 2 threads");
    assert_eq!(measured.len(), 2);
    for l in &measured {
        // 1e8 bytes/s and 1e8 flop/s are below any machine that runs the suite; 1e13 above
        assert!((1e8..1e13).contains(&l.bandwidth), "{l:?}");
        assert!((1e8..1e13).contains(&l.peak), "{l:?}");
    }
    let printed = table(&measured, 2);
    let rows: Vec<&str> = printed.lines().skip(2).collect();
    assert_eq!(rows.len(), 2, "{printed}");
    assert!(rows[1].trim_start().starts_with('2'), "{printed}");
    let ridge: f64 = rows[0].split_whitespace().last().unwrap().parse().unwrap();
    let expected = measured[0].peak / measured[0].bandwidth;
    assert!((ridge - expected).abs() <= 0.005 + 1e-9 * expected, "{printed}");
}

#[test]
fn pddo_bench_machine_prints_the_limits_and_refuses_a_scene() {
    let run = std::process::Command::new(crate::common::pddo_bin())
        .args(["bench", "--machine", "--threads", "1", "--repeats", "1"])
        .output()
        .expect("pddo runs");
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let out = String::from_utf8_lossy(&run.stdout);
    assert!(
        out.contains("STREAM triad") && out.contains("ridge flop/byte"),
        "{out}"
    );
    let refused = std::process::Command::new(crate::common::pddo_bin())
        .args(["bench", "--machine", "--scene", "cases/square_droplet.toml"])
        .output()
        .expect("pddo runs");
    assert_eq!(refused.status.code(), Some(2));
}
