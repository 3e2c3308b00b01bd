//! Criterion benchmarks: one configuration on the two-link fast path, on the general path
//! (the arm's chain) and by the planar closed forms, a 256 × 256 joint-space map (per-configuration time = total / 65 536), and the
//! streaming summary of a 1024 × 1024 joint grid (total / 1 048 576).
#![allow(missing_docs, clippy::unwrap_used)]

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use opspace::analysis::analyze_closed_form;
use opspace::analysis::chain::analyze_chain;
use opspace::analysis::two_link::TwoLink;
use opspace::model::planar_chain::chain_of;
use opspace::workspace::map_into;
use opspace::{analyze, map, preset, Arm, MapRequest};

fn benches(c: &mut Criterion) {
    let arm = Arm::try_new(&preset("khatib-burdick-1986-initial").unwrap()).unwrap();
    let tl = TwoLink::new(&arm).unwrap();
    c.bench_function("two_link_fast_path_one_configuration", |b| {
        b.iter(|| tl.sample_at(black_box([0.3, 1.2]), 1.0));
    });
    // The general path: the arm's chain in the plane (built once, as a caller with many
    // configurations does), then the one analysis of every arm; beside it the planar
    // closed forms it is tested against, and `opspace::analyze`, which builds the chain.
    let two = chain_of(&arm).unwrap();
    c.bench_function("general_path_one_configuration_n2", |b| {
        b.iter(|| analyze_chain(&two, black_box(&[0.3, 1.2]), &[]).unwrap());
    });
    c.bench_function("planar_closed_form_one_configuration_n2", |b| {
        b.iter(|| analyze_closed_form(&arm, black_box(&[0.3, 1.2]), &[]).unwrap());
    });
    c.bench_function("analyze_with_its_chain_built_n2", |b| {
        b.iter(|| analyze(&arm, black_box(&[0.3, 1.2]), &[]).unwrap());
    });
    let three = Arm::try_new(&preset("planar-3r-orientation").unwrap()).unwrap();
    let three_chain = chain_of(&three).unwrap();
    c.bench_function("general_path_one_configuration_n3_m3", |b| {
        b.iter(|| analyze_chain(&three_chain, black_box(&[0.3, 1.2, -0.5]), &[]).unwrap());
    });
    c.bench_function("planar_closed_form_one_configuration_n3_m3", |b| {
        b.iter(|| analyze_closed_form(&three, black_box(&[0.3, 1.2, -0.5]), &[]).unwrap());
    });
    // The closed-form 2-row singular values against nalgebra's SVD (README's claim).
    let e0 = opspace::nalgebra::DMatrix::from_row_slice(2, 2, &[2.1, -80.0, 42.9, -21.3]);
    c.bench_function("singular_values_2x2_closed_form", |b| {
        b.iter(|| opspace::analysis::transmission::extreme_singular_values(black_box(&e0)));
    });
    c.bench_function("singular_values_2x2_nalgebra_svd", |b| {
        b.iter(|| black_box(&e0).clone().svd(false, false).singular_values);
    });
    // The explorer's workspace summary: the exact Cartesian grid and its live quadrature.
    c.bench_function("summary_cartesian_128x128_both_elbows", |b| {
        b.iter(|| {
            opspace::summary(&arm, opspace::Space::Cartesian, black_box([128, 128])).unwrap()
        });
    });
    c.bench_function("summary_joint_quadrature_96x96", |b| {
        b.iter(|| {
            opspace::workspace::cartesian_summary_by_joint_quadrature(&arm, black_box([96, 96]))
                .unwrap()
        });
    });
    let mut group = c.benchmark_group("map_256x256");
    group.throughput(Throughput::Elements(256 * 256));
    group.sample_size(20);
    group.bench_function("two_link_joint_space", |b| {
        b.iter(|| map(&arm, black_box(&MapRequest::joint(256, 256))).unwrap());
    });
    let mut reused = map(&arm, &MapRequest::joint(256, 256)).unwrap();
    group.bench_function("two_link_joint_space_into_reused_storage", |b| {
        b.iter(|| map_into(&arm, black_box(&MapRequest::joint(256, 256)), &mut reused).unwrap());
    });
    group.finish();
    // A planar arm off the two-link fast path: the general kernel (its chain in the plane).
    let mut group = c.benchmark_group("map_64x64");
    group.throughput(Throughput::Elements(64 * 64));
    group.sample_size(20);
    group.bench_function("planar_3r_general_kernel", |b| {
        b.iter(|| map(&three, black_box(&MapRequest::joint(64, 64))).unwrap());
    });
    group.finish();
    // The streaming summary (issue: memory that does not grow with the grid), per
    // configuration against the map kernel above: 1024² = 1 048 576 configurations.
    let mut group = c.benchmark_group("summary_1024x1024");
    group.throughput(Throughput::Elements(1024 * 1024));
    group.sample_size(10);
    group.bench_function("two_link_joint_space", |b| {
        b.iter(|| opspace::summary(&arm, opspace::Space::Joint, black_box([1024, 1024])).unwrap());
    });
    group.finish();
}

criterion_group!(analysis, benches);
criterion_main!(analysis);
