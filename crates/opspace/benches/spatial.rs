//! Criterion benchmarks of the spatial core on one core: the whole analysis of one
//! Panda and one UR5 configuration (position and pose tasks), the building blocks that
//! Pinocchio's 3.2 µs covers (A, J, g, b, A⁻¹, E, Λ), and the velocity products alone (the
//! O(n³) floor of the worst-case velocity terms).
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use opspace::analysis::chain::analyze_chain;
use opspace::analysis::chain::chain_operational_model;
use opspace::analysis::kernel::chain_figures_in;
use opspace::dynamics::chain::{
    gravity_torque, inverse_dynamics, jacobian, velocity_products, Kinematics, ProductTables,
};
use opspace::model::{chain_preset, SerialChain, ToolTask};

fn chain(name: &str, task: ToolTask) -> SerialChain {
    let mut d = chain_preset(name).unwrap();
    d.task = task;
    SerialChain::try_new(&d).unwrap()
}

fn benches(c: &mut Criterion) {
    for (name, q, qd) in [
        (
            "franka-panda",
            vec![0.3, -0.6, 0.2, -2.1, 0.4, 1.9, 0.7],
            vec![0.5, -0.4, 0.3, 0.6, -0.7, 0.8, -0.2],
        ),
        (
            "ur5",
            vec![0.3, -1.0, 1.3, -1.2, 1.5, 0.4],
            vec![0.5, -0.4, 0.3, 0.6, -0.7, 0.8],
        ),
    ] {
        let position = chain(name, ToolTask::position());
        let pose = chain(name, ToolTask::pose());
        let mut group = c.benchmark_group(name);
        group.bench_function("whole_analysis_position", |b| {
            b.iter(|| analyze_chain(&position, black_box(&q), &[]).unwrap());
        });
        // The workspace path: the velocity products' tables held from one call to the next,
        // as every map, summary and capability map holds them.
        let mut tables = ProductTables::default();
        group.bench_function("whole_analysis_position_figures_on_the_stack", |b| {
            b.iter(|| chain_figures_in(&position, black_box(&q), &mut tables).unwrap());
        });
        group.bench_function("whole_analysis_pose_figures_on_the_stack", |b| {
            b.iter(|| chain_figures_in(&pose, black_box(&q), &mut tables).unwrap());
        });
        group.bench_function("whole_analysis_position_figures_fresh_tables", |b| {
            b.iter(|| opspace::analysis::kernel::chain_figures(&position, black_box(&q)).unwrap());
        });
        group.bench_function("whole_analysis_pose", |b| {
            b.iter(|| analyze_chain(&pose, black_box(&q), &[]).unwrap());
        });
        // Pinocchio's building blocks: kinematics, A, J, g, b (one RNEA), A⁻¹, E, Λ.
        group.bench_function("blocks_a_j_g_b_ainv_e_lambda", |b| {
            b.iter(|| {
                let k = Kinematics::of(&position, black_box(&q));
                let j = jacobian(&k);
                let model = chain_operational_model(&position, &k, &j).unwrap();
                let g = gravity_torque(&position, &k);
                let bias = inverse_dynamics(&position, &k, &qd, &[]);
                (model, g, bias)
            });
        });
        let k = Kinematics::of(&position, &q);
        group.bench_function("velocity_products_floor", |b| {
            b.iter(|| velocity_products(black_box(&k)));
        });
        group.bench_function("kinematics", |b| {
            b.iter(|| Kinematics::of(&position, black_box(&q)));
        });
        group.finish();
    }
}

criterion_group!(spatial, benches);

fn parts(c: &mut Criterion) {
    let pose = chain("franka-panda", ToolTask::pose());
    let q = [0.3, -0.6, 0.2, -2.1, 0.4, 1.9, 0.7];
    let a = analyze_chain(&pose, &q, &[]).unwrap();
    let position = chain("franka-panda", ToolTask::position());
    let p = analyze_chain(&position, &q, &[]).unwrap();
    let mut group = c.benchmark_group("franka-panda-parts");
    group.bench_function("inscribed_ball_6x7", |b| {
        b.iter(|| opspace::analysis::polytope::inscribed_ball(black_box(&a.e_zero)));
    });
    group.bench_function("singular_values_6x7_gram", |b| {
        b.iter(|| {
            opspace::analysis::transmission::gram_extreme_singular_values(black_box(&a.e_zero))
        });
    });
    group.bench_function("inscribed_ball_3x7", |b| {
        b.iter(|| opspace::analysis::polytope::inscribed_ball(black_box(&p.e_zero)));
    });
    group.bench_function("singular_values_3x7_closed_form", |b| {
        b.iter(|| {
            opspace::analysis::transmission::gram_extreme_singular_values(black_box(&p.e_zero))
        });
    });
    group.bench_function("singular_values_3x7_nalgebra_svd", |b| {
        b.iter(|| opspace::analysis::transmission::extreme_singular_values(black_box(&p.e_zero)));
    });
    group.finish();
}

criterion_group!(spatial_parts, parts);

/// The Panda's capability map (position task, 5 cm voxels) from 2¹⁶ configurations, on
/// every core: the time per configuration is this over 65 536.
fn capability(c: &mut Criterion) {
    use opspace::workspace::capability::{CapabilityMap, CapabilityRequest, Resolution};
    let panda = chain("franka-panda", ToolTask::position());
    let request = CapabilityRequest {
        resolution: Resolution::Edge(0.05),
        samples: 1 << 16,
        seed: 1,
    };
    let mut group = c.benchmark_group("franka-panda-capability");
    group.sample_size(10);
    group.bench_function("map_65536_configurations_5cm", |b| {
        b.iter(|| CapabilityMap::build(&panda, black_box(&request)).unwrap());
    });
    group.bench_function("summary_65536_configurations", |b| {
        b.iter(|| opspace::workspace::chain::chain_summary(&panda, black_box(1 << 16), 1).unwrap());
    });
    group.finish();
}

criterion_group!(spatial_capability, capability);
criterion_main!(spatial, spatial_parts, spatial_capability);
