//! Benchmarks of the finite-element core on structured square meshes of
//! about 1e3, 1e4 and 1e5 DOFs (steel, Example 1's material):
//!
//! - `assemble`: `SystemMatrices::assemble` (pattern, scatter map, K and M values);
//! - `reassemble`: refilling K and M values on the existing pattern;
//! - `triplets`: the baseline of building K and M from triplets with faer;
//! - `argsort_refill`: the other baseline, faer's pattern from
//!   `try_new_from_indices` computed once and K and M refilled with
//!   `new_from_argsort` (which allocates the values each time);
//! - `cholesky_symbolic`: the symbolic analysis (AMD) of `M* = (2/dt^2) M + 2 beta K`;
//! - `cholesky_numeric`: its numeric LL^T into preallocated storage (`Par::Seq`);
//! - `solve`: one solve with the factor, preallocated workspace;
//! - `stiffness_times`: `y = K x`.
//!
//! `fe_kinds`: `assemble` and `reassemble` of K and M on a square of each
//! element kind at the same number of nodes (5041 nodes, 10 082 DOFs; Q8,
//! which has no centre nodes, 4961 nodes), and `cholesky_numeric` of its
//! `M*`: the cost of a kind at equal resolution in DOFs.
//!
//! The sizes of L are printed once per mesh. Settings are modest (10
//! samples, short measurement) so that the whole run takes a few minutes.

use std::hint::black_box;
use std::time::Duration;

use contact2d::assembly::{
    element_consistent_mass, element_stiffness, BodyRef, DofMap, MassMatrix, SystemMatrices,
};
use contact2d::element::ElementKind;
use contact2d::material::{Isotropic, Material};
use contact2d::mesh::Mesh;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LltRef, SymbolicCholesky,
    SymmetricOrdering,
};
use faer::sparse::linalg::SupernodalThreshold;
use faer::sparse::{Pair, SparseColMat, SymbolicSparseColMat, Triplet};
use faer::{Conj, Par, Side};

/// Square meshes: (n + 1)^2 nodes, 2 (n + 1)^2 DOFs = 968, 10 082, 100 352.
const SIZES: [usize; 3] = [21, 70, 223];

fn steel() -> Material {
    Material::plane_stress(
        Isotropic {
            youngs_modulus: 2.058e11,
            poissons_ratio: 0.3,
            density: 7850.0,
        },
        0.001,
    )
    .unwrap()
}

fn mesh(n: usize) -> Mesh {
    Mesh::rectangle([0.0, 0.0], [0.1, 0.1], n, n).unwrap()
}

fn label(mesh: &Mesh) -> String {
    format!("{}_dofs", 2 * mesh.node_count())
}

#[path = "support/kind_meshes.rs"]
mod kind_meshes;

/// Each kind with its cells per side: 5041 nodes (Q8: 4961).
const KINDS: [(ElementKind, usize); 5] = [
    (ElementKind::Triangle3, 70),
    (ElementKind::Quadrilateral4, 70),
    (ElementKind::Triangle6, 35),
    (ElementKind::Quadrilateral8, 40),
    (ElementKind::Quadrilateral9, 35),
];

fn kinds(c: &mut Criterion) {
    let mat = steel();
    let mut group = c.benchmark_group("fe_kinds");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for (kind, cells) in KINDS {
        let mesh = kind_meshes::rectangle_of(kind, 0.1, 0.1, cells, cells);
        let id = format!("{}_{}_dofs", kind.name(), 2 * mesh.node_count());
        let dofs = DofMap::new(&[mesh.node_count()]);
        let bodies = [BodyRef::new(&mesh, &mat)];
        group.bench_function(BenchmarkId::new("assemble", &id), |b| {
            b.iter(|| {
                SystemMatrices::assemble(black_box(&bodies), &dofs, MassMatrix::Consistent).unwrap()
            })
        });
        let mut sys = SystemMatrices::assemble(&bodies, &dofs, MassMatrix::Consistent).unwrap();
        group.bench_function(BenchmarkId::new("reassemble", &id), |b| {
            b.iter(|| sys.reassemble(black_box(&bodies)).unwrap())
        });
        let a = sys.combination(2.0 / (1e-6 * 1e-6), 0.5);
        let sym = symbolic(&sys, SupernodalThreshold::AUTO);
        println!(
            "{id}: {} elements, nnz(K) = {}, L storage = {} values",
            mesh.element_count(),
            sys.stiffness().compute_nnz(),
            sym.len_val()
        );
        let mut l_values = vec![0.0; sym.len_val()];
        let mut factor_mem =
            MemBuffer::new(sym.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()));
        group.bench_function(BenchmarkId::new("cholesky_numeric", &id), |b| {
            b.iter(|| {
                sym.factorize_numeric_llt(
                    &mut l_values,
                    black_box(a.as_ref()),
                    Side::Lower,
                    LltRegularization::default(),
                    Par::Seq,
                    MemStack::new(&mut factor_mem),
                    Default::default(),
                )
                .map(|_| ())
                .unwrap()
            })
        });
    }
    group.finish();
}

fn triplet_assembly(
    mesh: &Mesh,
    mat: &Material,
) -> (SparseColMat<usize, f64>, SparseColMat<usize, f64>) {
    let n = 2 * mesh.node_count();
    let mut k = Vec::with_capacity(64 * mesh.element_count());
    let mut m = Vec::with_capacity(64 * mesh.element_count());
    for conn in mesh.elements() {
        let coords: [[f64; 2]; 4] = std::array::from_fn(|a| mesh.nodes()[conn[a]]);
        let ke = element_stiffness(&coords, mat).unwrap();
        let me = element_consistent_mass(&coords, mat).unwrap();
        for p in 0..8 {
            for q in 0..8 {
                let (gp, gq) = (2 * conn[p / 2] + p % 2, 2 * conn[q / 2] + q % 2);
                k.push(Triplet::new(gp, gq, ke[p][q]));
                m.push(Triplet::new(gp, gq, me[p][q]));
            }
        }
    }
    (
        SparseColMat::try_new_from_triplets(n, n, &k).unwrap(),
        SparseColMat::try_new_from_triplets(n, n, &m).unwrap(),
    )
}

/// faer's own refill path: indices once, then element values in triplet
/// order and `new_from_argsort` for K and M.
struct ArgsortAssembly {
    symbolic: SymbolicSparseColMat<usize>,
    argsort: faer::sparse::Argsort<usize>,
    k: Vec<f64>,
    m: Vec<f64>,
}

impl ArgsortAssembly {
    fn new(mesh: &Mesh) -> ArgsortAssembly {
        let n = 2 * mesh.node_count();
        let mut idx = Vec::with_capacity(64 * mesh.element_count());
        for conn in mesh.elements() {
            for p in 0..8 {
                for q in 0..8 {
                    idx.push(Pair::new(2 * conn[p / 2] + p % 2, 2 * conn[q / 2] + q % 2));
                }
            }
        }
        let (symbolic, argsort) = SymbolicSparseColMat::try_new_from_indices(n, n, &idx).unwrap();
        ArgsortAssembly {
            symbolic,
            argsort,
            k: vec![0.0; idx.len()],
            m: vec![0.0; idx.len()],
        }
    }

    fn refill(
        &mut self,
        mesh: &Mesh,
        mat: &Material,
    ) -> (SparseColMat<usize, f64>, SparseColMat<usize, f64>) {
        for (e, conn) in mesh.elements().iter().enumerate() {
            let coords: [[f64; 2]; 4] = std::array::from_fn(|a| mesh.nodes()[conn[a]]);
            let ke = element_stiffness(&coords, mat).unwrap();
            let me = element_consistent_mass(&coords, mat).unwrap();
            for p in 0..8 {
                for q in 0..8 {
                    self.k[64 * e + 8 * p + q] = ke[p][q];
                    self.m[64 * e + 8 * p + q] = me[p][q];
                }
            }
        }
        (
            SparseColMat::new_from_argsort(self.symbolic.clone(), &self.argsort, &self.k).unwrap(),
            SparseColMat::new_from_argsort(self.symbolic.clone(), &self.argsort, &self.m).unwrap(),
        )
    }
}

/// M* = (2/dt^2) M + 2 beta K with dt = h / c (the paper's choice), beta = 1/4.
fn m_star(sys: &SystemMatrices, mesh: &Mesh, mat: &Material) -> SparseColMat<usize, f64> {
    let dt = mesh.characteristic_length() / mat.dilatational_wave_speed();
    sys.combination(2.0 / (dt * dt), 2.0 * 0.25)
}

fn symbolic(sys: &SystemMatrices, threshold: SupernodalThreshold) -> SymbolicCholesky<usize> {
    let params = CholeskySymbolicParams {
        supernodal_flop_ratio_threshold: threshold,
        ..Default::default()
    };
    factorize_symbolic_cholesky(sys.pattern(), Side::Lower, SymmetricOrdering::Amd, params).unwrap()
}

fn benches(c: &mut Criterion) {
    let mat = steel();
    let mut group = c.benchmark_group("fe");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for n in SIZES {
        let mesh = mesh(n);
        let id = label(&mesh);
        let dofs = DofMap::new(&[mesh.node_count()]);
        let bodies = [BodyRef::new(&mesh, &mat)];

        group.bench_with_input(BenchmarkId::new("assemble", &id), &bodies, |b, bodies| {
            b.iter(|| {
                SystemMatrices::assemble(black_box(bodies), &dofs, MassMatrix::Consistent).unwrap()
            })
        });
        let mut sys = SystemMatrices::assemble(&bodies, &dofs, MassMatrix::Consistent).unwrap();
        group.bench_function(BenchmarkId::new("reassemble", &id), |b| {
            b.iter(|| sys.reassemble(black_box(&bodies)).unwrap())
        });
        group.bench_function(BenchmarkId::new("triplets", &id), |b| {
            b.iter(|| triplet_assembly(black_box(&mesh), &mat))
        });

        let mut faer_refill = ArgsortAssembly::new(&mesh);
        group.bench_function(BenchmarkId::new("argsort_refill", &id), |b| {
            b.iter(|| faer_refill.refill(black_box(&mesh), &mat))
        });

        let a = m_star(&sys, &mesh, &mat);
        group.bench_function(BenchmarkId::new("cholesky_symbolic", &id), |b| {
            b.iter(|| symbolic(black_box(&sys), SupernodalThreshold::AUTO))
        });
        let sym = symbolic(&sys, SupernodalThreshold::AUTO);
        let simplicial = symbolic(&sys, SupernodalThreshold::FORCE_SIMPLICIAL);
        println!(
            "{id}: nnz(K) = {}, nnz(L) = {} (AMD), L storage = {} values ({})",
            sys.stiffness().compute_nnz(),
            simplicial.len_val(),
            sym.len_val(),
            match sym.raw() {
                faer::sparse::linalg::cholesky::SymbolicCholeskyRaw::Simplicial(_) => "simplicial",
                faer::sparse::linalg::cholesky::SymbolicCholeskyRaw::Supernodal(_) => "supernodal",
            }
        );
        let mut l_values = vec![0.0; sym.len_val()];
        let mut factor_mem =
            MemBuffer::new(sym.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()));
        let reg = LltRegularization::default();
        group.bench_function(BenchmarkId::new("cholesky_numeric", &id), |b| {
            b.iter(|| {
                sym.factorize_numeric_llt(
                    &mut l_values,
                    black_box(a.as_ref()),
                    Side::Lower,
                    reg,
                    Par::Seq,
                    MemStack::new(&mut factor_mem),
                    Default::default(),
                )
                .map(|_| ())
                .unwrap()
            })
        });
        sym.factorize_numeric_llt(
            &mut l_values,
            a.as_ref(),
            Side::Lower,
            reg,
            Par::Seq,
            MemStack::new(&mut factor_mem),
            Default::default(),
        )
        .unwrap();
        let llt = LltRef::new(&sym, &l_values);
        let mut solve_mem = MemBuffer::new(sym.solve_in_place_scratch::<f64>(1, Par::Seq));
        let mut rhs = faer::Mat::<f64>::from_fn(sys.free_dof_count(), 1, |i, _| (i as f64).sin());
        group.bench_function(BenchmarkId::new("solve", &id), |b| {
            b.iter(|| {
                llt.solve_in_place_with_conj(
                    Conj::No,
                    rhs.as_mut(),
                    Par::Seq,
                    MemStack::new(&mut solve_mem),
                );
            })
        });
        let x: Vec<f64> = (0..sys.free_dof_count())
            .map(|i| (i as f64).cos())
            .collect();
        let mut y = vec![0.0; x.len()];
        group.bench_function(BenchmarkId::new("stiffness_times", &id), |b| {
            b.iter(|| sys.stiffness_times(black_box(&x), &mut y))
        });
    }
    group.finish();
}

criterion_group!(fe_benches, benches, kinds);
criterion_main!(fe_benches);
