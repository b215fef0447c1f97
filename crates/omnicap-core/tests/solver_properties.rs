//! Invariants of the basin recursion (model.md section 6).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use omnicap_core::{Basin, Config, Problem, Solve, Sweeper, UNCAPTURABLE, ZeroStep};
use proptest::prelude::*;

fn config(m: u32, zero_step: ZeroStep) -> Config {
    let mut c = Config::nao_paper();
    c.analysis.grid = m;
    c.analysis.zero_step = zero_step;
    c
}

/// Solves on the caller's pool (`threads: None`) or inside a pool of
/// `threads` workers that the test builds and installs: the library never
/// builds one itself.
fn solve_with(problem: &Problem, threads: Option<usize>, budget: usize) -> Basin {
    let run = || {
        Solve::new(problem)
            .cache_budget_bytes(budget)
            .run()
            .unwrap()
    };
    match threads {
        None => run(),
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(run),
    }
}

/// N(x) = min over grid inputs of L(x, u), computed by the canonical
/// `Problem::input_level`: the table is the fixed point it claims to be.
fn assert_fixed_point(problem: &Problem, levels: &[u8]) {
    let grid = problem.grid();
    for idx in 0..grid.state_count() {
        let x = grid.state(idx);
        let best = (0..grid.input_count())
            .map(|j| problem.input_level(levels, &x, grid.input(j)))
            .min()
            .unwrap();
        assert_eq!(best, levels[idx], "state {:?}", grid.state_coords(idx));
    }
}

#[test]
fn table_is_the_fixed_point_of_l() {
    for zs in [ZeroStep::Disk, ZeroStep::Capsule] {
        let problem = Problem::new(&config(10, zs)).unwrap();
        let basin = solve_with(&problem, None, usize::MAX);
        assert_fixed_point(&problem, basin.levels());
    }
}

#[test]
fn bit_identical_for_1_2_4_threads_and_without_cache() {
    let problem = Problem::new(&config(12, ZeroStep::Disk)).unwrap();
    let reference = solve_with(&problem, Some(1), usize::MAX);
    for threads in [2, 4] {
        assert_eq!(solve_with(&problem, Some(threads), usize::MAX), reference);
    }
    // a zero cache budget forces the streaming path
    assert_eq!(solve_with(&problem, Some(2), 0), reference);
    assert!(reference.converged_at() >= 3);
}

#[test]
fn pure_sweeps_nest_and_reproduce_the_driver() {
    let problem = Problem::new(&config(8, ZeroStep::Disk)).unwrap();
    let basin = solve_with(&problem, None, usize::MAX);
    let sweeper = Sweeper::new(&problem);
    let mut table = vec![UNCAPTURABLE; problem.grid().state_count()];
    let mut level = 1u8;
    loop {
        let next = sweeper.sweep(&table, level);
        // P_{N-1} within P_N: nothing assigned is lost or changed
        for (a, b) in table.iter().zip(&next) {
            if *a != UNCAPTURABLE {
                assert_eq!(a, b);
            } else {
                assert!(*b == UNCAPTURABLE || *b == level);
            }
        }
        let added = next.iter().filter(|&&l| l == level).count();
        table = next;
        if added == 0 {
            break;
        }
        level += 1;
    }
    assert_eq!(table, basin.levels());
    assert_eq!(level as usize, basin.converged_at() + 1);
}

#[test]
fn capsule_never_smaller_than_disk() {
    for m in [6, 9, 12] {
        let disk = solve_with(
            &Problem::new(&config(m, ZeroStep::Disk)).unwrap(),
            None,
            usize::MAX,
        );
        let capsule = solve_with(
            &Problem::new(&config(m, ZeroStep::Capsule)).unwrap(),
            None,
            usize::MAX,
        );
        for (d, c) in disk.levels().iter().zip(capsule.levels()) {
            assert!(c <= d, "capsule level {c} > disk level {d}");
        }
        assert!(capsule.capturable() > disk.capturable());
    }
}

#[test]
fn mirror_symmetry() {
    // theta -> pi - theta on both angles (and the input angle) maps the model
    // onto itself; with M even and a fan symmetric about pi/2 the grid too.
    let m = 12u32;
    let problem = Problem::new(&config(m, ZeroStep::Disk)).unwrap();
    let basin = solve_with(&problem, None, usize::MAX);
    let grid = problem.grid();
    let mut off_diagonal = 0;
    for idx in 0..grid.state_count() {
        let [a, b, c, d] = grid.state_coords(idx);
        let b_m = (m / 2 + m - b % m) % m;
        let mirrored = grid.state_index([a, b_m, c, m - d]);
        assert_eq!(
            basin.levels()[idx],
            basin.levels()[mirrored],
            "{:?} vs {:?}",
            [a, b, c, d],
            grid.state_coords(mirrored)
        );
        off_diagonal += (mirrored != idx && basin.levels()[idx] != UNCAPTURABLE) as usize;
    }
    // the symmetry relates distinct capturable states, not only fixed points
    assert!(off_diagonal > 1000, "{off_diagonal}");
}

#[test]
fn paper_preset_converges_past_level_four() {
    // notes.md: with Table I the basin still grows at N = 5 and 6.
    let problem = Problem::new(&Config::nao_paper()).unwrap();
    let basin = solve_with(&problem, None, usize::MAX);
    assert!(
        basin.converged_at() >= 6,
        "{:?}",
        basin.new_states_per_level()
    );
    assert_eq!(
        basin.basin_sizes().last().copied(),
        Some(basin.capturable())
    );
    // notes.md: no capturable state on the r_cp,max face at M = 20
    let grid = problem.grid();
    let on_face = (0..grid.state_count())
        .filter(|&i| grid.state_coords(i)[0] == 20 && basin.levels()[i] != UNCAPTURABLE)
        .count();
    assert_eq!(on_face, 0);
    assert_eq!(basin.capturable_on_outer_face(grid), 0);
    // a domain too small for the basin is noticed
    let mut c = Config::nao_paper();
    c.analysis.icp_max_m = 0.1;
    c.analysis.grid = 10;
    let small = Problem::new(&c).unwrap();
    let b = solve_with(&small, None, usize::MAX);
    assert!(b.capturable_on_outer_face(small.grid()) > 0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]
    #[test]
    fn random_robots_nest_and_fix(
        w in 0.02f64..0.06,
        v in 0.5f64..2.0,
        dt in 0.0f64..0.2,
        r_min in 0.06f64..0.12,
        span in 0.05f64..0.15,
        th_min in 5.0f64..60.0,
        th_span in 40.0f64..110.0,
        m in 3u32..7,
        capsule in any::<bool>(),
    ) {
        let mut c = Config::nao_paper();
        c.robot.foot_radius_m = w;
        c.robot.swing_speed_mps = v;
        c.robot.min_step_duration_s = dt;
        c.robot.step_length_min_m = r_min;
        c.robot.step_length_max_m = r_min + span;
        c.robot.theta_f_min_deg = th_min;
        c.robot.theta_f_max_deg = (th_min + th_span).min(179.0);
        c.analysis.icp_max_m = w + 0.16;
        c.analysis.grid = m;
        c.analysis.zero_step = if capsule { ZeroStep::Capsule } else { ZeroStep::Disk };
        let problem = Problem::new(&c).unwrap();
        let cached = solve_with(&problem, Some(2), usize::MAX);
        let streaming = solve_with(&problem, Some(1), 0);
        prop_assert_eq!(&cached, &streaming);
        assert_fixed_point(&problem, cached.levels());
        let counts = Basin::from_levels(problem.grid(), cached.levels().to_vec()).unwrap();
        prop_assert_eq!(counts.new_states_per_level(), cached.new_states_per_level());
        let rebuilt = Basin::with_counts(problem.grid(), cached.levels().to_vec(), cached.new_states_per_level().to_vec()).unwrap();
        prop_assert_eq!(&rebuilt, &cached);
    }
}
