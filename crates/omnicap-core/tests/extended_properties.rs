//! Invariants of the extended model (E1: CoP choices, E2: double support).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use omnicap_core::config::CopConfig;
use omnicap_core::{Basin, Config, Problem, Solve, UNCAPTURABLE, ZeroStep};

fn config(m: u32, zero_step: ZeroStep, rings: u32, directions: u32, t_ds: f64) -> Config {
    let mut c = Config::nao_paper();
    c.analysis.grid = m;
    c.analysis.zero_step = zero_step;
    c.analysis.cop = CopConfig { rings, directions };
    c.robot.double_support_s = t_ds;
    c
}

fn solve(c: &Config) -> Basin {
    Solve::new(&Problem::new(c).unwrap()).run().unwrap()
}

fn solve_in(c: &Config, threads: usize, budget: usize) -> Basin {
    let p = Problem::new(c).unwrap();
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| Solve::new(&p).cache_budget_bytes(budget).run().unwrap())
}

/// The paper's CoP is one of E1's choices, so N_E1(x) <= N_paper(x) at
/// every state: the E1 basin contains the paper's level by level (the
/// E1 preset R = 2, K = 8 strictly).
#[test]
fn e1_basin_contains_the_paper_basin_level_by_level() {
    for zs in [ZeroStep::Disk, ZeroStep::Capsule] {
        let paper = solve(&config(10, zs, 1, 1, 0.0));
        for (r, k) in [(1, 4), (2, 8), (3, 2)] {
            let e1 = solve(&config(10, zs, r, k, 0.0));
            for (i, (a, b)) in paper.levels().iter().zip(e1.levels()).enumerate() {
                assert!(b <= a, "{zs:?} R {r} K {k} state {i}: E1 {b} > paper {a}");
            }
            // cumulative |P_N| level by level
            let (ps, es) = (paper.basin_sizes(), e1.basin_sizes());
            for n in 0..ps.len().max(es.len()) {
                let p = ps.get(n).or(ps.last()).copied().unwrap_or(0);
                let e = es.get(n).or(es.last()).copied().unwrap_or(0);
                assert!(e >= p, "{zs:?} R {r} K {k} |P_{}|: {e} < {p}", n + 1);
            }
            if (r, k) == (2, 8) {
                // the E1 preset enlarges the basin (a CoP behind the ICP
                // and off its ray, K = 2 or 4, may add nothing at M = 10)
                assert!(e1.capturable() > paper.capturable(), "{zs:?} R {r} K {k}");
            }
        }
    }
}

/// Double support only lets the ICP run further from the feet, so E2's
/// basin lies within the capsule model's, and as T_ds -> 0 it approaches
/// it: the number of states that differ shrinks to none.
#[test]
fn e2_approaches_the_capsule_model_as_t_ds_vanishes() {
    let capsule = solve(&config(10, ZeroStep::Capsule, 1, 1, 0.0));
    let mut last = usize::MAX;
    let mut diffs = Vec::new();
    for t_ds in [0.2, 0.05, 0.01, 1e-3, 1e-5, 1e-9] {
        let e2 = solve(&config(10, ZeroStep::Capsule, 1, 1, t_ds));
        let differ = capsule
            .levels()
            .iter()
            .zip(e2.levels())
            .filter(|(a, b)| a != b)
            .count();
        for (a, b) in capsule.levels().iter().zip(e2.levels()) {
            assert!(b >= a, "T_ds {t_ds}: E2 level {b} below the capsule's {a}");
        }
        assert!(
            differ <= last,
            "T_ds {t_ds}: {differ} differ, more than {last}"
        );
        last = differ;
        diffs.push(differ);
    }
    assert!(diffs[0] > 100, "{diffs:?}");
    assert_eq!(last, 0, "{diffs:?}");
}

/// theta -> pi - theta on every angle maps the extended model onto itself:
/// CoP direction j goes to K - j, and the double-support hull is symmetric.
#[test]
fn mirror_symmetry_of_the_extended_model() {
    let m = 12u32;
    for c in [
        config(m, ZeroStep::Disk, 2, 8, 0.0),
        config(m, ZeroStep::Capsule, 1, 1, 0.05),
        config(m, ZeroStep::Capsule, 2, 4, 0.05),
    ] {
        let problem = Problem::new(&c).unwrap();
        let basin = Solve::new(&problem).run().unwrap();
        let grid = problem.grid();
        let mut related = 0;
        for idx in 0..grid.state_count() {
            let [a, b, cc, d] = grid.state_coords(idx);
            let b_m = (m / 2 + m - b % m) % m;
            let mirrored = grid.state_index([a, b_m, cc, m - d]);
            assert_eq!(
                basin.levels()[idx],
                basin.levels()[mirrored],
                "{:?}: {:?} vs {:?}",
                c.analysis.cop,
                [a, b, cc, d],
                grid.state_coords(mirrored)
            );
            related += (mirrored != idx && basin.levels()[idx] != UNCAPTURABLE) as usize;
        }
        assert!(related > 1000, "{related}");
    }
}

/// The same tables for 1, 2 and 4 threads, and on the recomputing path
/// (no code cache).
#[test]
fn extended_tables_are_bit_identical_for_1_2_4_threads_and_without_cache() {
    let c = config(10, ZeroStep::Capsule, 2, 4, 0.05);
    let reference = solve_in(&c, 1, usize::MAX);
    for threads in [2, 4] {
        assert_eq!(solve_in(&c, threads, usize::MAX), reference);
    }
    assert_eq!(solve_in(&c, 2, 0), reference);
    assert!(reference.converged_at() >= 2);
}

/// N(x) = min over grid landings and CoP choices of L(x, (u, cop)): the
/// table is the fixed point of the extended L, and `input_level` is that
/// minimum over the choices.
#[test]
fn extended_table_is_the_fixed_point_of_l() {
    let c = config(8, ZeroStep::Capsule, 2, 3, 0.05);
    let problem = Problem::new(&c).unwrap();
    let basin = Solve::new(&problem).run().unwrap();
    let grid = problem.grid();
    let choices = problem.model().cop_choices().len();
    assert_eq!(choices, 6);
    for idx in 0..grid.state_count() {
        let x = grid.state(idx);
        let mut best = UNCAPTURABLE;
        for j in 0..grid.input_count() {
            let u = grid.input(j);
            let per_choice = (0..choices)
                .map(|q| problem.input_level_cop(basin.levels(), &x, u, q))
                .min()
                .unwrap();
            assert_eq!(per_choice, problem.input_level(basin.levels(), &x, u));
            best = best.min(per_choice);
        }
        assert_eq!(
            best,
            basin.levels()[idx],
            "state {:?}",
            grid.state_coords(idx)
        );
    }
}
