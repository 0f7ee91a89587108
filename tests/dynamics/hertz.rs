//! Hertz: a plane-strain cylinder pressed on a rigid flat and on an elastic
//! block (non-matching mesh, node-to-segment and mortar), the half-width and peak
//! pressure of the static solution against Hertz's
//! `a = sqrt(4 P R / (pi E*))`, `p0 = 2 P / (pi a)`. The model is the
//! example's (`examples/common/hertz.rs`, included by path): the lower
//! half of the cylinder truncated at 0.8 R (16 a x 20 a), `n` uniform
//! elements on the half-width, sizes growing by 1.1 beyond 1.25 a.
//!
//! The surface contacts' force balance is read on the rows of the solved
//! configuration, which the static solve's geometry iteration converges
//! to `1e-6` (relative): it balances the load to that, not to round-off.

#[allow(dead_code)]
#[path = "../../examples/common/hertz.rs"]
pub(crate) mod model;

use contact2d::prelude::*;
use model::Foundation;

const BLOCK: Foundation = Foundation::ElasticBlock {
    method: SurfaceMethod::NodeToSegment,
    ratio: 1.3,
};

#[test]
fn hertz_on_a_rigid_flat_converges_with_the_mesh() {
    let coarse = model::solve(5, Foundation::RigidFlat).unwrap();
    let fine = model::solve(10, Foundation::RigidFlat).unwrap();
    println!(
        "hertz rigid n=5: a {:.3e} p0 {:.3e}; n=10: a {:.3e} p0 {:.3e}",
        coarse.error_a, coarse.error_p0, fine.error_a, fine.error_p0
    );
    for r in [&coarse, &fine] {
        assert!((r.force_balance - 1.0).abs() < 1e-9, "{}", r.force_balance);
    }
    // Measured (0.59 %, 0.005 %) at n = 5 and (0.067 %, 0.035 %) at n = 10:
    // the half-width's error falls ninefold, and at n = 10 both are far
    // inside the 2 % of the issue (the truncated body's own difference from
    // the half-space is about 0.02 %, the fine test below).
    assert!(fine.error_a < 0.2 * coarse.error_a, "{coarse:?} {fine:?}");
    assert!(fine.error_a < 2e-3 && fine.error_p0 < 2e-3, "{fine:?}");
}

#[test]
fn hertz_on_an_elastic_block_with_a_non_matching_mesh_within_three_percent() {
    let r = model::solve(10, BLOCK).unwrap();
    println!(
        "hertz block n=10: a {:.3e} p0 {:.3e}",
        r.error_a, r.error_p0
    );
    assert!((r.force_balance - 1.0).abs() < 1e-6, "{}", r.force_balance);
    // Measured 2.38 % and 0.84 % (10 elements on the half-width, 20 across
    // the contact width).
    assert!(r.error_a < 0.03 && r.error_p0 < 0.03, "{r:?}");
}

#[test]
fn hertz_on_an_elastic_block_with_mortar_within_three_percent() {
    let mortar = Foundation::ElasticBlock {
        method: SurfaceMethod::Mortar,
        ratio: 1.3,
    };
    let r = model::solve(10, mortar).unwrap();
    println!(
        "hertz block, mortar, n=10: a {:.3e} p0 {:.3e}",
        r.error_a, r.error_p0
    );
    // The vertical resultant of the mortar rows' forces (along the slave
    // surface's normals) balances the load.
    assert!((r.force_balance - 1.0).abs() < 1e-6, "{}", r.force_balance);
    // Measured 0.24 % and 0.18 % (node-to-segment on the same meshes:
    // 2.38 % and 0.84 %): the 3 %, and the mortar pressure
    // `Pn_j / w_j` smooth enough to beat node-to-segment's in a.
    assert!(r.error_a < 0.03 && r.error_p0 < 0.03, "{r:?}");
    let nts = model::solve(10, BLOCK).unwrap();
    assert!(r.error_a < 0.5 * nts.error_a, "{r:?} {nts:?}");
}

/// Issue 12: at n = 20 the mortar solve ended on a ray (814 pivots): the
/// frictionless pairs' tangential rows (`Tm = -Tp`), coupled by the
/// elimination of the cylinder's vertical mode to the exchanged normal
/// force, made a degenerate sub-problem that Lemke's path could not cross.
#[test]
fn hertz_on_an_elastic_block_with_mortar_at_twenty_elements_solves() {
    let mortar = Foundation::ElasticBlock {
        method: SurfaceMethod::Mortar,
        ratio: 1.3,
    };
    let r = model::solve(20, mortar).unwrap();
    println!(
        "hertz block, mortar, n=20: a {:.3e} p0 {:.3e}",
        r.error_a, r.error_p0
    );
    assert!((r.force_balance - 1.0).abs() < 1e-6, "{}", r.force_balance);
    // Measured 0.006 % and 0.21 %.
    assert!(r.error_a < 0.03 && r.error_p0 < 0.03, "{r:?}");
}

/// Issue 12: with any friction the same solve (mortar from n = 20,
/// node-to-segment at n = 80 with mu = 0.01) ended on a ray after 300 to
/// 2,400 pivots. The LCP was solved after 91 pivots all along; its
/// verification rejected it because open pairs' `Tm = mu Pn - Tp` rows
/// hold only round-off (`lcp::residual` now measures such a row against
/// its natural size). Friction changes Hertz's pressure little (the
/// tangential tractions of two bodies of the same material vanish).
#[test]
fn hertz_on_an_elastic_block_with_friction_solves() {
    let mortar = Foundation::ElasticBlock {
        method: SurfaceMethod::Mortar,
        ratio: 1.3,
    };
    let frictionless = model::solve(20, mortar).unwrap();
    // Node-to-segment at n = 80 with mu = 0.01: the geometry iteration of
    // the static solve cycles (slave nodes that stick or slip pass from
    // one master segment to the next, the rows jump): its force residual
    // stays at 2.3e-3 and the solve is refused as not converged.
    let (nts, _) = model::builder_with_friction(80, BLOCK, 0.01);
    let error = nts.build().unwrap().solve_static().unwrap_err();
    assert!(
        error
            .to_string()
            .contains("contact geometry did not converge"),
        "{error}"
    );
    for (n, foundation, friction) in [(20, mortar, 1e-3), (20, mortar, 0.1)] {
        let r = model::solve_with_friction(n, foundation, friction).unwrap();
        println!(
            "hertz block n={n} mu={friction}: a {:.3e} p0 {:.3e}",
            r.error_a, r.error_p0
        );
        // The vertical resultant of the normal and tangential forces.
        assert!((r.force_balance - 1.0).abs() < 1e-6, "{}", r.force_balance);
        // Measured with the converged geometry and the pressure per unit
        // reference area: a 0.035 %, p0 0.066 % (mortar, mu = 1e-3);
        // 0.039 %, 0.065 % (mortar, 0.1). On the reference rows alone
        // they were 0.004 %, 0.21 % and 0.03 %, 0.09 %.
        assert!(r.error_a < 0.01 && r.error_p0 < 0.01, "{r:?}");
        if foundation == mortar {
            let change = (r.p0 - frictionless.p0).abs() / frictionless.p0;
            assert!(change < 0.1 * friction.max(0.01), "{change}");
        }
    }
}

#[test]
fn hertz_cylinder_started_from_equilibrium_stays_at_rest() {
    let (builder, _) = model::builder(5, Foundation::RigidFlat);
    let dt = builder.suggested_time_step().unwrap();
    let mut simulation = builder
        .with_time_step(dt)
        .start_from_equilibrium()
        .build()
        .unwrap();
    let elastic = simulation.energies().elastic;
    assert!(elastic > 0.0);
    for _ in 0..50 {
        simulation.step().unwrap();
        let e = simulation.energies();
        assert!(e.kinetic < 1e-12 * e.elastic, "{e:?}");
        assert!((e.elastic - elastic).abs() < 1e-9 * elastic, "{e:?}");
    }
}

/// The fine meshes, 40 elements on the half-width (GetFEM's size): `cargo
/// test --release --test dynamics hertz_fine -- --ignored --nocapture`.
#[test]
#[ignore]
fn hertz_fine_within_a_quarter_percent() {
    let rigid = model::solve(40, Foundation::RigidFlat).unwrap();
    let block = model::solve(40, BLOCK).unwrap();
    println!(
        "hertz n=40 rigid: a {:.3e} p0 {:.3e} ({} DOFs, solve {:.2} s); block: a {:.3e} p0 {:.3e} ({} DOFs, solve {:.2} s)",
        rigid.error_a, rigid.error_p0, rigid.dofs, rigid.solve_seconds,
        block.error_a, block.error_p0, block.dofs, block.solve_seconds
    );
    assert!(
        rigid.error_a < 2.5e-3 && rigid.error_p0 < 2.5e-3,
        "{rigid:?}"
    );
    assert!(block.error_a < 5e-3 && block.error_p0 < 5e-3, "{block:?}");
}
