//! The roofline of a step: the fraction of the nearer limit a pass reaches at a known rate, the
//! build's cost following what it is asked to write, and the table of a scene.

use pddo::kernels::operators::{GradientOrder, OperatorRequest};
use pddo_cli::commands::machine::Limits;
use pddo_cli::commands::roofline::{operators, table, Measured, Work};
use std::path::Path;

const LIMITS: Limits = Limits {
    threads: 1,
    bandwidth: 1e10,
    peak: 1e11,
    vector: true,
};

/// The (bound, fraction in %) column of a pass's row.
fn bound_and_fraction(table: &str, slot: &str) -> (String, f64) {
    let row = table
        .lines()
        .find(|l| l.starts_with(slot))
        .unwrap_or_else(|| panic!("no {slot} row in\n{table}"));
    let fields: Vec<&str> = row.split_whitespace().collect();
    let fraction = fields[fields.len() - 1].trim_end_matches('%').parse().unwrap();
    (fields[fields.len() - 2].to_string(), fraction)
}

#[test]
fn a_pass_reaches_its_rate_over_the_nearer_limit() {
    // 1e6 points: 100 flop and 100 B each in 0.02 s stream 5 GB/s at 1 flop/B, below the ridge
    // of 10: half the bandwidth roof; 1000 flop and 10 B each in 0.04 s are 25 GFLOP/s at
    // 100 flop/B: a quarter of the peak
    let passes = [
        Measured {
            slot: "streaming",
            seconds: 0.02,
            work: Work {
                flops: 100.0,
                bytes: 100.0,
            },
        },
        Measured {
            slot: "arithmetic",
            seconds: 0.04,
            work: Work {
                flops: 1000.0,
                bytes: 10.0,
            },
        },
    ];
    let t = table(1_000_000, 0.08, &passes, &LIMITS);
    let (bound, fraction) = bound_and_fraction(&t, "streaming");
    assert_eq!(bound, "memory");
    approx::assert_relative_eq!(fraction, 50.0, epsilon = 0.05);
    let (bound, fraction) = bound_and_fraction(&t, "arithmetic");
    assert_eq!(bound, "FMA");
    approx::assert_relative_eq!(fraction, 25.0, epsilon = 0.05);
    let rest = t.lines().find(|l| l.starts_with("rest")).unwrap();
    assert!(rest.ends_with("25.0"), "{rest}");
}

#[test]
fn the_build_costs_what_it_is_asked_to_write() {
    let first = OperatorRequest {
        gradient: Some(GradientOrder::First),
        ..OperatorRequest::default()
    };
    let with_laplacian = OperatorRequest {
        laplacian: true,
        ..first
    };
    let (a, b) = (operators(&first), operators(&with_laplacian));
    // the Laplacian's function per bond (written: 16 B) and the 5x5 system per point
    approx::assert_relative_eq!(b.fluid_bond.bytes - a.fluid_bond.bytes, 16.0);
    assert!(b.fluid_bond.flops > a.fluid_bond.flops);
    assert!(b.point.flops >= a.point.flops + 500.0);
}

#[test]
fn a_scene_lists_its_counted_passes_with_their_limits() {
    let t = pddo_cli::commands::bench::roofline(Path::new("cases/square_droplet.toml"), &[0.025], 2, &[1], 1)
        .expect("the roofline runs");
    for slot in [
        "neighbour_search.core",
        "operators.core",
        "drift.flow",
        "forces.flow",
    ] {
        let (bound, fraction) = bound_and_fraction(&t, slot);
        assert!(bound == "memory" || bound == "FMA", "{t}");
        assert!(fraction > 0.0 && fraction.is_finite(), "{t}");
    }
    assert!(t.contains("fluid points"), "{t}");
}
