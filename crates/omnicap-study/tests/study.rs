#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The comparison and the Fig. 4 case search on small grids: invariants
//! that hold by construction, determinism, and the documented case criteria.

use std::f64::consts::PI;
use std::sync::{Mutex, OnceLock};

use omnicap_control::{Controller, ControllerOptions, Lookup};
use omnicap_core::conventional::Conventional;
use omnicap_core::{Config, Problem, Solve, UNCAPTURABLE, ZeroStep};
use omnicap_study::{
    CompareOptions, Comparison, MethodKind, Population, Reference, Rollout, compare,
    conventional_rollout, fig4_cases, fig4_search, omnicap_rollout, population_states,
};

type Solved = Vec<((u32, ZeroStep), Problem, Vec<u8>)>;

fn solved(m: u32, zero_step: ZeroStep) -> (Problem, Vec<u8>) {
    static CACHE: OnceLock<Mutex<Solved>> = OnceLock::new();
    let mut guard = CACHE.get_or_init(Default::default).lock().unwrap();
    if let Some((_, p, l)) = guard.iter().find(|(k, _, _)| *k == (m, zero_step)) {
        return (p.clone(), l.clone());
    }
    let mut c = Config::nao_paper();
    c.analysis.grid = m;
    c.analysis.zero_step = zero_step;
    let p = Problem::new(&c).unwrap();
    let basin = Solve::new(&p).run().unwrap();
    guard.push(((m, zero_step), p.clone(), basin.levels().to_vec()));
    (p, basin.into_levels())
}

fn run(m: u32, zero_step: ZeroStep, options: &CompareOptions) -> (Problem, Vec<u8>, Comparison) {
    let (p, l) = solved(m, zero_step);
    let c = compare(&p, &l, options, &|_, _| {}).unwrap();
    (p, l, c)
}

fn check_bookkeeping(c: &Comparison) {
    assert_eq!(c.methods.len(), 2 + 3);
    for m in &c.methods {
        let mut made = 0;
        for p in &m.per_n {
            let k = &p.counts;
            assert_eq!(k.made, k.held + k.failed, "{} N = {}", m.method, p.n);
            assert!(k.held_early <= k.held);
            assert!(k.failed_out_of_fan + k.failed_no_landing <= k.failed);
            assert!(p.n >= 1);
            made += k.made;
        }
        assert_eq!(made, m.total.made);
        assert_eq!(m.total.made, m.total.held + m.total.failed);
        assert_eq!(m.total.made + m.no_claim, c.states, "{}", m.method);
        // N = 1 claims cannot hold "early"
        if let Some(p) = m.per_n.iter().find(|p| p.n == 1) {
            assert_eq!(p.counts.held_early, 0);
        }
    }
}

#[test]
fn bookkeeping_and_exact_level_one_claims_hold() {
    for (m, zs) in [
        (8, ZeroStep::Disk),
        (10, ZeroStep::Disk),
        (10, ZeroStep::Capsule),
    ] {
        let (_, levels, c) = run(m, zs, &CompareOptions::default());
        check_bookkeeping(&c);
        let basin = levels.iter().filter(|&&l| l != UNCAPTURABLE).count() as u64;
        assert_eq!(c.states, basin);
        let exact = &c.methods[0];
        assert_eq!(exact.lookup, Some(Lookup::Exact));
        assert_eq!(exact.kind, MethodKind::Omnicap);
        // Level-1 claims of the exact lookup mean f(x, u) in P0 on the exact
        // image, which is what the rollout tests: they hold by construction.
        let one = exact.per_n.iter().find(|p| p.n == 1).unwrap();
        assert!(one.counts.made > 0);
        assert_eq!(one.counts.held, one.counts.made, "M = {m} {zs:?}");
        // At a grid state both omnicap modes claim the stored level N(x).
        let mut hist = std::collections::BTreeMap::new();
        for &l in levels.iter().filter(|&&l| l != UNCAPTURABLE) {
            *hist.entry(u32::from(l)).or_insert(0u64) += 1;
        }
        for method in &c.methods[..2] {
            assert_eq!(method.no_claim, 0, "{}", method.method);
            let claims: std::collections::BTreeMap<u32, u64> =
                method.per_n.iter().map(|p| (p.n, p.counts.made)).collect();
            assert_eq!(claims, hist, "{}", method.method);
        }
        // Both modes take the same first step, so their level-1 claims agree.
        let near_one = c.methods[1].per_n.iter().find(|p| p.n == 1).unwrap();
        assert_eq!(near_one.counts, one.counts);
        // Conventional methods never leave the fan (nearest admissible landing).
        for method in &c.methods[2..] {
            assert_eq!(method.kind, MethodKind::Conventional);
            assert_eq!(method.total.failed_out_of_fan, 0);
            assert_eq!(method.total.failed_no_landing, 0);
        }
    }
}

#[test]
fn exact_level_one_rollouts_capture_in_one_step() {
    let (p, l) = solved(10, ZeroStep::Disk);
    let ctl = Controller::new(p.clone(), l.clone(), ControllerOptions::default()).unwrap();
    let model = p.model();
    let mut checked = 0;
    for i in population_states(&p, &l, Population::Basin) {
        if l[i] != 1 {
            continue;
        }
        let x = p.grid().state(i);
        assert_eq!(
            omnicap_rollout(&ctl, Reference::Icp, &x),
            Rollout::Held { claim: 1, steps: 1 }
        );
        // and independently of the rollout code: the chosen landing captures
        let d = ctl.decide_state(&x, x.icp.to_xy(), None);
        let u = d.landing_support().unwrap();
        assert!(model.is_admissible(u));
        assert!(model.captures(&x, u));
        checked += 1;
    }
    assert!(checked > 100);
}

#[test]
fn results_do_not_depend_on_threads() {
    // the library runs on the caller's pool: the test installs one of 1 and 2 threads
    let in_pool = |n: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| run(10, ZeroStep::Disk, &CompareOptions::default()))
    };
    let (_, _, a) = in_pool(1);
    let (_, _, b) = in_pool(2);
    let (_, _, c) = run(10, ZeroStep::Disk, &CompareOptions::default());
    assert_eq!(a, b);
    assert_eq!(a, c);
}

#[test]
fn domain_population_and_options() {
    let options = CompareOptions {
        population: Population::Domain,
        reference: Reference::Swing,
        tau_s: vec![0.1],
        ..CompareOptions::default()
    };
    let (p, levels, c) = run(8, ZeroStep::Disk, &options);
    assert_eq!(c.states as usize, p.grid().state_count());
    assert_eq!(c.methods.len(), 3);
    let basin = levels.iter().filter(|&&l| l != UNCAPTURABLE).count() as u64;
    for m in &c.methods[..2] {
        assert_eq!(m.total.made, basin, "{}", m.method);
        assert_eq!(m.no_claim, c.states - basin);
    }
    for m in &c.methods {
        let k = &m.total;
        assert_eq!(k.made, k.held + k.failed);
        assert_eq!(k.made + m.no_claim, c.states);
    }
    // A bad tau_s or refine is an error, not a panic.
    let (p, l) = solved(8, ZeroStep::Disk);
    for bad in [
        CompareOptions {
            tau_s: vec![-1.0],
            ..CompareOptions::default()
        },
        CompareOptions {
            refine: 0,
            ..CompareOptions::default()
        },
    ] {
        assert!(compare(&p, &l, &bad, &|_, _| {}).is_err());
    }
    assert!(compare(&p, &l[1..], &CompareOptions::default(), &|_, _| {}).is_err());
}

#[test]
fn conventional_rollout_by_hand() {
    let (p, _) = solved(8, ZeroStep::Disk);
    let model = p.model();
    let conv = Conventional::new(model, 0.1).unwrap();
    // ICP right at the edge of the foot towards the swing side: it does not
    // move; the nearest admissible landing (0.09 m straight ahead on the ray)
    // leaves the ICP 0.05 m from the new foot: not in P0 after one step.
    let x = omnicap_core::State::new(0.04, PI / 2.0, 0.09, PI / 2.0);
    match conventional_rollout(&conv, &x) {
        Rollout::Held { claim, .. } | Rollout::Failed { claim, .. } => assert_eq!(claim, 2),
        Rollout::NoClaim => panic!("expected a claim"),
    }
    // ICP far behind the support foot at a long step time: no claim.
    let conv = Conventional::new(model, 0.52).unwrap();
    let x = omnicap_core::State::new(0.2, 1.5 * PI, 0.15, PI / 2.0);
    assert_eq!(conventional_rollout(&conv, &x), Rollout::NoClaim);
}

#[test]
fn fig4_cases_meet_their_criteria() {
    let (p, levels) = solved(20, ZeroStep::Disk);
    let [c1, c2, c3] = fig4_cases(&p, &levels).unwrap();
    let w = p.model().foot_radius_m();
    // Cases 1 and 2: same ICP on the swing side, Case 2's swing foot farther
    // from it, Case 1's region wide with a 1-step part, Case 2's much smaller.
    assert_eq!(c1.state.icp, c2.state.icp);
    assert_eq!(c1.index[..2], c2.index[..2]);
    assert!(c1.state.icp.theta > 0.0 && c1.state.icp.theta < PI);
    let dist = |s: &omnicap_study::Fig4Case| {
        let [a, b] = s.state.icp.to_xy();
        let [c, d] = s.state.swing.to_xy();
        (a - c).hypot(b - d)
    };
    assert!(dist(&c2) > dist(&c1) * 2.0);
    assert!(c1.region.contains_key(&1) && c1.region.len() >= 2);
    assert!(c2.region_total() > 0);
    assert!(c2.region_total() * 10 < c1.region_total());
    // Case 3: ICP outside the foot, opposite the swing foot, only a 2-step region.
    assert!(c3.state.icp.theta > PI && c3.state.icp.theta < 2.0 * PI);
    assert!(c3.state.icp.r > w);
    assert_eq!(c3.region.keys().copied().collect::<Vec<_>>(), vec![2]);
    assert_eq!(c3.level, 2);
    // The stored region sizes are those of the level function.
    for c in [&c1, &c2, &c3] {
        let counts = omnicap_core::level_counts(
            p.capture_regions(&levels, &c.state, &omnicap_core::candidates(&p, 1))
                .into_iter()
                .map(|(_, l)| l),
        );
        for (&n, &k) in &c.region {
            assert_eq!(counts[n as usize], k, "{} N = {n}", c.name);
        }
        assert_eq!(c.level, c.region.keys().next().copied().unwrap());
    }
}

/// On small grids some Fig. 4 cases exist and others do not: the search
/// says which, case by case, instead of failing as a whole, and agrees with `fig4_cases` where all exist.
#[test]
fn fig4_search_reports_each_case() {
    let (p, levels) = solved(6, ZeroStep::Disk);
    let [c1, c2, c3] = fig4_search(&p, &levels).unwrap();
    let (c1, c2) = (c1.unwrap(), c2.unwrap());
    assert_eq!(c1.name, "Case 1");
    assert_eq!(c2.name, "Case 2");
    assert!(c1.region.contains_key(&1));
    let missing = c3.unwrap_err();
    assert!(
        matches!(&missing, omnicap_study::StudyError::NotFound(m) if m.contains("Case 3")),
        "{missing}"
    );
    assert!(fig4_cases(&p, &levels).is_err());

    let (p, levels) = solved(4, ZeroStep::Disk);
    let found = fig4_search(&p, &levels).unwrap();
    assert!(found.iter().all(Result::is_err), "{found:?}");

    let (p, levels) = solved(20, ZeroStep::Disk);
    let all = fig4_cases(&p, &levels).unwrap();
    let each = fig4_search(&p, &levels).unwrap().map(Result::unwrap);
    assert_eq!(all, each);
    assert!(fig4_search(&p, &levels[1..]).is_err());
}
