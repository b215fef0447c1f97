//! The sole (feet.md F1-F3, model.md section 11) in the model and the
//! solver: hand-computed 2-D touchdowns, P0 at each edge, and properties of
//! the basins (the disk inside the square sole, growth with the sole,
//! mirror symmetry, the fixed point of L, thread independence).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use omnicap_core::{
    Basin, Config, Polar, Problem, Solve, State, Successor, TouchdownIcp, UNCAPTURABLE, ZeroStep,
};

fn sole(m: u32, length_m: f64, width_m: f64, zero_step: ZeroStep) -> Config {
    let mut c = Config::nao_paper();
    c.analysis.grid = m;
    c.analysis.zero_step = zero_step;
    c.robot.set_sole(length_m, width_m);
    c
}

fn disk(m: u32) -> Config {
    let mut c = Config::nao_paper();
    c.analysis.grid = m;
    c
}

fn solve(c: &Config) -> (Problem, Basin) {
    let p = Problem::new(c).unwrap();
    let b = Solve::new(&p).run().unwrap();
    (p, b)
}

fn close(a: [f64; 2], b: [f64; 2]) {
    assert!(
        (a[0] - b[0]).abs() < 1e-15 && (a[1] - b[1]).abs() < 1e-15,
        "{a:?} vs {b:?}"
    );
}

/// F2 by hand on the 0.10 x 0.08 sole (L/2 = 0.05, W/2 = 0.04), a step of
/// dt_min = 0.1 s (the landing on the swing foot), e = exp(0.571839) =
/// 1.771522: beside a side the ICP runs straight away from the side (x
/// kept, not radially as the disk's eq. 10), beyond a corner away from
/// the corner, and inside it stays put exactly.
#[test]
fn touchdowns_by_hand() {
    let p = Problem::new(&sole(10, 0.10, 0.08, ZeroStep::Disk)).unwrap();
    let model = p.model();
    let e = ((9.81f64 / 0.3).sqrt() * 0.1).exp();
    assert!((e - 1.771522).abs() < 1e-6, "{e}");
    let u = Polar::new(0.12, 100f64.to_radians());
    let [ux, uy] = u.to_xy();
    let cases = [
        // beside the -y side: c = (0.02, -0.04)
        ([0.02, -0.07], [0.02, -0.04], [0.02, -0.04 - 0.03 * e]),
        // beside the front (+x) side: c = (0.05, 0.01)
        ([0.09, 0.01], [0.05, 0.01], [0.05 + 0.04 * e, 0.01]),
        // beyond the (+x, +y) corner: c = the corner
        (
            [0.08, 0.06],
            [0.05, 0.04],
            [0.05 + 0.03 * e, 0.04 + 0.02 * e],
        ),
        // beyond the (-x, -y) corner
        (
            [-0.07, -0.05],
            [-0.05, -0.04],
            [-0.05 - 0.02 * e, -0.04 - 0.01 * e],
        ),
        // inside, off the inscribed disk: c = the ICP, no motion
        ([0.045, -0.02], [0.045, -0.02], [0.045, -0.02]),
    ];
    for (icp, cop, td) in cases {
        let icp_polar = Polar::from_xy(icp[0], icp[1]);
        let x = State {
            icp: icp_polar,
            swing: u,
        };
        let s = model.step(&x, u);
        assert_eq!(s.duration_s, 0.1);
        close(s.cop_xy, cop);
        let got = TouchdownIcp::from_polar(s.icp_at_touchdown).xy();
        close(got, td);
        close(s.icp_next_xy, [td[0] - ux, uy - td[1]]);
        assert_eq!(s.icp_next_xy, s.icp_touchdown_next_xy);
        assert_eq!(
            s.next.swing,
            Polar::new(u.r, std::f64::consts::PI - u.theta)
        );
    }
    // inside: exactly put (the CoP on the ICP)
    let icp = Polar::new(0.03, 0.4).to_xy();
    let x = State {
        icp: Polar::new(0.03, 0.4),
        swing: Polar::new(0.1, 1.5),
    };
    let s = model.step(&x, u);
    assert_eq!(s.cop_xy, icp);
    assert_eq!(s.icp_next_xy, [icp[0] - ux, uy - icp[1]]);
}

/// F3: P0 is the open sole: a reset ICP on an edge or corner is not
/// captured, just inside is. The capsule adds the hull of both soles: for a
/// landing at 48 deg the old sole sits at (-ux, uy) of the new frame (up
/// and to the -x side), so the +x and -y edges stay the hull's edges while
/// the -x and +y edges lie inside the hull.
#[test]
fn zero_step_on_and_near_each_edge() {
    for zero_step in [ZeroStep::Disk, ZeroStep::Capsule] {
        let p = Problem::new(&sole(10, 0.10, 0.08, zero_step)).unwrap();
        let grid = p.grid();
        let u = grid.input(grid.input_index(5, 2));
        assert!((u.theta.to_degrees() - 48.0).abs() < 1e-9);
        let u_xy = u.to_xy();
        let swing = grid.swing_after(u);
        let at = |icp: [f64; 2]| {
            // the same point in the old frame: (alpha + ux, uy - beta)
            let td = TouchdownIcp::from_xy([icp[0] + u_xy[0], u_xy[1] - icp[1]]);
            p.classify_reset(icp, td, u_xy, swing) == Successor::Captured
        };
        let (hx, hy) = (0.05f64, 0.04f64);
        let capsule = zero_step == ZeroStep::Capsule;
        for (edge, in_hull) in [
            ([hx, 0.0], false),
            ([0.0, -hy], false),
            ([hx, -hy], false),
            ([-hx, -hy], false),
            ([hx, hy], false),
            ([-hx, 0.0], true),
            ([0.0, hy], true),
        ] {
            assert_eq!(at(edge), capsule && in_hull, "{zero_step:?} {edge:?}");
            let inside = [edge[0] * (1.0 - 1e-12), edge[1] * (1.0 - 1e-12)];
            assert!(at(inside), "{zero_step:?} {inside:?}");
            let outside = [edge[0] * (1.0 + 1e-9), edge[1] * (1.0 + 1e-9)];
            assert_eq!(at(outside), capsule && in_hull, "{zero_step:?} {outside:?}");
        }
        // one ulp inside each edge
        for p_in in [
            [hx.next_down(), 0.0],
            [-hx.next_down(), 0.0],
            [0.0, hy.next_down()],
            [0.0, -hy.next_down()],
        ] {
            assert!(at(p_in), "{zero_step:?} {p_in:?}");
        }
    }
}

/// Balanced grid states get level 0 exactly where the ICP is inside the
/// sole, the rest of the table is the fixed point of L (the scalar
/// `Problem::input_level` against the solver's rows), for both P0s.
#[test]
fn balanced_states_and_the_fixed_point_of_l() {
    for zero_step in [ZeroStep::Disk, ZeroStep::Capsule] {
        let (p, b) = solve(&sole(8, 0.127, 0.078, zero_step));
        let grid = p.grid();
        let mut balanced = 0;
        for idx in 0..grid.state_count() {
            let x = grid.state(idx);
            let inside = p.model().foot().contains(x.icp.to_xy());
            assert_eq!(b.levels()[idx] == 0, inside, "{zero_step:?} {idx}");
            if inside {
                balanced += 1;
                continue;
            }
            let best = (0..grid.input_count())
                .map(|j| p.input_level(b.levels(), &x, grid.input(j)))
                .min()
                .unwrap();
            assert_eq!(best, b.levels()[idx], "{zero_step:?} state {idx}");
        }
        assert!(balanced > 100, "{balanced}");
        assert_eq!(b.balanced(), balanced);
        // a stored table rebuilds the same basin; a balanced state with a
        // level, or a level 0 elsewhere, is refused
        let again = Basin::from_levels(grid, b.levels().to_vec()).unwrap();
        assert_eq!(again, b);
        let first = b.levels().iter().position(|&l| l == 0).unwrap();
        let mut bad = b.levels().to_vec();
        bad[first] = 1;
        let e = Basin::from_levels(grid, bad).unwrap_err();
        assert!(e.to_string().contains("balanced"), "{e}");
        let other = b.levels().iter().position(|&l| l != 0).unwrap();
        let mut bad = b.levels().to_vec();
        bad[other] = 0;
        assert!(Basin::from_levels(grid, bad).is_err());
    }
}

/// A square sole of side 2w holds the disk of radius w and starts the
/// r_cp axis at the same w: every |P_N| is at least the disk's, and at
/// M = 6 and 8 every grid state's level is at most the disk's. State by
/// state this is not a theorem (model.md section 11): the CoP at the
/// nearest point of a larger set need not help. At M = 10 the state
/// (r_cp, theta_cp) = (0.136 m, 72 deg), swing (0.22 m, 62 deg) is
/// captured in one step with the disk (its CoP on the ICP's ray pushes
/// the ICP outward along 72 deg) but not with the square, whose nearest
/// CoP on the +y side pushes it straight along +y, away from every
/// landing that the disk's step reaches.
#[test]
fn square_sole_contains_the_disk_basins() {
    fn sizes(b: &Basin) -> Vec<usize> {
        (1..=6u8)
            .map(|n| b.levels().iter().filter(|&&l| l <= n).count())
            .collect()
    }
    for m in [6, 8, 10, 12] {
        let (pd, d) = solve(&disk(m));
        let (ps, s) = solve(&sole(m, 0.08, 0.08, ZeroStep::Disk));
        let worse: Vec<usize> = (0..d.levels().len())
            .filter(|&i| s.levels()[i] > d.levels()[i])
            .collect();
        if m <= 8 {
            assert!(worse.is_empty(), "M = {m}: {worse:?}");
        }
        for (n, (ds, ss)) in sizes(&d).into_iter().zip(sizes(&s)).enumerate() {
            assert!(ss >= ds, "M = {m} |P_{}| {ss} < {ds}", n + 1);
        }
        assert!(s.capturable() > d.capturable());
        if m == 10 {
            let idx = pd.grid().state_index([6, 2, 10, 3]);
            assert!(worse.contains(&idx), "{worse:?}");
            let x = pd.grid().state(idx);
            let captures = |p: &Problem| {
                (0..p.grid().input_count())
                    .any(|j| p.successor(&x, p.grid().input(j)) == Successor::Captured)
            };
            assert!(captures(&pd) && !captures(&ps));
            assert!(worse.len() < 10, "{worse:?}");
        }
    }
}

/// A longer sole (the same width, so the same grid) never raises a level.
#[test]
fn basins_grow_with_the_sole() {
    let m = 8;
    let mut prev: Option<Basin> = None;
    for length in [0.08, 0.10, 0.127, 0.16] {
        let (_, b) = solve(&sole(m, length, 0.08, ZeroStep::Disk));
        if let Some(p) = &prev {
            for (idx, (a, c)) in p.levels().iter().zip(b.levels()).enumerate() {
                assert!(c <= a, "length {length} state {idx}: {c} > {a}");
            }
            assert!(b.capturable() > p.capturable(), "length {length}");
        }
        prev = Some(b);
    }
}

/// model.md section 6.4 with a sole: the rectangle is symmetric about the
/// y axis, so theta -> pi - theta maps the model onto itself.
#[test]
fn sole_mirror_symmetry() {
    let m = 12u32;
    let (p, b) = solve(&sole(m, 0.10, 0.08, ZeroStep::Capsule));
    assert_mirror_symmetric(&p, &b, m, "the paper's model");
}

/// Every grid state's level equals its mirror image's (theta_cp -> pi -
/// theta_cp, theta_sw -> pi - theta_sw on the M-interval grid), with more
/// than 1000 capturable states off the mirror's axis.
fn assert_mirror_symmetric(p: &Problem, b: &omnicap_core::Basin, m: u32, what: &str) {
    let grid = p.grid();
    let mut off_diagonal = 0;
    for idx in 0..grid.state_count() {
        let [a, bb, c, d] = grid.state_coords(idx);
        let b_m = (m / 2 + m - bb % m) % m;
        let mirrored = grid.state_index([a, b_m, c, m - d]);
        assert_eq!(
            b.levels()[idx],
            b.levels()[mirrored],
            "{what} {:?}",
            [a, bb, c, d]
        );
        off_diagonal += (mirrored != idx && b.levels()[idx] != UNCAPTURABLE) as usize;
    }
    assert!(off_diagonal > 1000, "{what}: {off_diagonal}");
}

/// The solve of `p` on a pool of `threads` threads with a code cache of
/// `budget` bytes (0: none).
fn solve_on(p: &Problem, threads: usize, budget: usize) -> omnicap_core::Basin {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(|| Solve::new(p).cache_budget_bytes(budget).run().unwrap())
}

#[test]
fn sole_bit_identical_for_1_2_4_threads_and_without_cache() {
    let p = Problem::new(&sole(12, 0.127, 0.078, ZeroStep::Disk)).unwrap();
    let reference = solve_on(&p, 1, usize::MAX);
    for threads in [2, 4] {
        assert_eq!(solve_on(&p, threads, usize::MAX), reference);
    }
    assert_eq!(solve_on(&p, 2, 0), reference);
    assert!(reference.converged_at() >= 2 && reference.balanced() > 0);
}

/// A fine r_cp axis (2 mm from w_in = 0.04 m, theta_cp lines at 72 and
/// 108 deg) has surrounding sets of balanced grid states that reach
/// outside the sole, where a step has level 1 = 1 + 0 without reaching P0
/// (feet.md F3; the controller's test `sole_level_one_through_balanced_states`
/// takes such a step from a state off the grid). The solver's table is
/// the fixed point of L there too.
#[test]
fn fixed_point_on_a_fine_radius_axis() {
    let mut c = sole(10, 0.10, 0.08, ZeroStep::Disk);
    c.analysis.icp_max_m = 0.06;
    let (p, b) = solve(&c);
    let grid = p.grid();
    for idx in 0..grid.state_count() {
        if b.levels()[idx] == 0 {
            continue;
        }
        let x = grid.state(idx);
        let best = (0..grid.input_count())
            .map(|j| p.input_level(b.levels(), &x, grid.input(j)))
            .min();
        assert_eq!(best, Some(b.levels()[idx]), "{idx}");
    }
    assert!(b.capturable() > b.balanced());
}

/// E1 (R = 2, K = 4) and E2 (T_ds = 0.05 s, capsule P0) with a sole.
fn sole_extended(m: u32, rings: u32, directions: u32, t_ds: f64) -> Config {
    let mut c = sole(m, 0.10, 0.08, ZeroStep::Capsule);
    c.analysis.cop.rings = rings;
    c.analysis.cop.directions = directions;
    c.robot.double_support_s = t_ds;
    c
}

/// Mirror symmetry (model.md section 6.4) with E1's choices on the sole
/// (the choice at theta_cp + phi_j mirrors to the one at pi - theta_cp -
/// phi_j, choice K - j) and with E2's hull, which the mirror maps onto
/// itself.
#[test]
fn sole_mirror_symmetry_with_choices_and_double_support() {
    let m = 10u32;
    for (rings, dirs, t_ds) in [(2, 4, 0.0), (1, 1, 0.05), (2, 4, 0.05)] {
        let (p, b) = solve(&sole_extended(m, rings, dirs, t_ds));
        assert_mirror_symmetric(&p, &b, m, &format!("R {rings} K {dirs} T_ds {t_ds}"));
    }
}

/// 1, 2 and 4 threads, with and without the code cache, give one table
/// with E1 and E2 on a sole; each model's table is the fixed point of L
/// over its (landing, choice) inputs.
#[test]
fn sole_extended_bit_identical_for_1_2_4_threads_and_the_fixed_point() {
    for (rings, dirs, t_ds) in [(2, 4, 0.0), (1, 1, 0.05), (2, 4, 0.05)] {
        let p = Problem::new(&sole_extended(8, rings, dirs, t_ds)).unwrap();
        let reference = solve_on(&p, 1, usize::MAX);
        for threads in [2, 4] {
            assert_eq!(
                solve_on(&p, threads, usize::MAX),
                reference,
                "{threads} threads"
            );
        }
        assert_eq!(solve_on(&p, 2, 0), reference);
        assert!(reference.converged_at() >= 2 && reference.balanced() > 0);
        let grid = p.grid();
        let choices = p.model().cop_choices().len();
        for idx in 0..grid.state_count() {
            if reference.levels()[idx] == 0 {
                continue;
            }
            let x = grid.state(idx);
            let best = (0..grid.input_count())
                .flat_map(|j| (0..choices).map(move |q| (j, q)))
                .map(|(j, q)| p.input_level_cop(reference.levels(), &x, grid.input(j), q))
                .min();
            assert_eq!(
                best,
                Some(reference.levels()[idx]),
                "R {rings} K {dirs} T_ds {t_ds} state {idx}"
            );
        }
    }
}
