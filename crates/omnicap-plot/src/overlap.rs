//! Curves that coincide, found from the data, and the complementary dashes
//! that keep every one of them visible.
//!
//! Two models or controllers often give the same result (the one-step and
//! the conventional stepper land alike; the paper's and the capsule P0's
//! basins end equal). Drawn one over the other, the last drawn hides the
//! others. Here a piece of curve that `k` series share is drawn by all `k`
//! in turn: member `j` of the group draws the `j`-th of every `k`
//! consecutive dashes along it, so the piece shows as dashes cycling
//! through the members' colours, and a series drawn alone stays solid.
//!
//! "Equal" is [`same_value`]: equal up to rounding (a relative 1e-9), never
//! "close": the figures say "coincide" only where the numbers are the same.

/// Relative tolerance of [`same_value`].
pub const SAME_VALUE_REL: f64 = 1e-9;

/// `a` and `b` are the same value up to rounding: `|a - b| <=
/// SAME_VALUE_REL * max(|a|, |b|, 1)`. Non-finite values equal nothing.
pub fn same_value(a: f64, b: f64) -> bool {
    a.is_finite()
        && b.is_finite()
        && (a - b).abs() <= SAME_VALUE_REL * a.abs().max(b.abs()).max(1.0)
}

/// Two keys are equal: the same length and [`same_value`] element by element.
fn same_key(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(&x, &y)| same_value(x, y))
}

/// Partitions series by key: series `i` (key `keys[i]`; `None`: the series
/// has no such piece) joins the group of the first earlier series whose key
/// is equal (same length, [`same_value`] element by element), otherwise it
/// starts a group. Groups come in the order of their first member, members
/// ascending; absent series are in no group. A piece of a polyline between
/// two points has the two values as key: curves coincide on it when both
/// ends are equal.
pub fn coinciding_groups(keys: &[Option<&[f64]>]) -> Vec<Vec<usize>> {
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (i, key) in keys.iter().enumerate() {
        let Some(key) = key else { continue };
        let found = groups
            .iter_mut()
            .find(|g| keys[g[0]].is_some_and(|first| same_key(first, key)));
        match found {
            Some(g) => g.push(i),
            None => groups.push(vec![i]),
        }
    }
    groups
}

/// Series that share a value at some points.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Coincidence {
    /// The series (indices, ascending), at least two.
    pub series: Vec<usize>,
    /// The points (indices, ascending) where exactly these series have the
    /// same value.
    pub points: Vec<usize>,
}

/// Where series coincide: `values[i][p]` is series `i` at point `p` (a
/// series may be shorter: it has no value at the later points). At each
/// point the series are grouped by [`coinciding_groups`]; each group of two
/// or more is reported with every point where it occurs. Ordered by the
/// number of points (most first), then by the series.
pub fn coincidences(values: &[&[f64]]) -> Vec<Coincidence> {
    let n_points = values.iter().map(|v| v.len()).max().unwrap_or(0);
    let mut out: Vec<Coincidence> = Vec::new();
    for p in 0..n_points {
        let keys: Vec<Option<&[f64]>> = values
            .iter()
            .map(|v| v.get(p..=p))
            .collect::<Vec<Option<&[f64]>>>();
        for g in coinciding_groups(&keys) {
            if g.len() < 2 {
                continue;
            }
            match out.iter_mut().find(|c| c.series == g) {
                Some(c) => c.points.push(p),
                None => out.push(Coincidence {
                    series: g,
                    points: vec![p],
                }),
            }
        }
    }
    out.sort_by(|a, b| {
        b.points
            .len()
            .cmp(&a.points.len())
            .then_with(|| a.series.cmp(&b.series))
    });
    out
}

/// Most dash pieces one segment is split into (a bound on the work for
/// absurd lengths; the figures' segments need far fewer).
const MAX_PIECES: usize = 4096;

/// The dash pattern of one member of a group of coinciding curves: along
/// the curve, dashes of `dash_px`, each followed by `gap_px`, taken by the
/// `members` in turn; this member draws dash `member`, `member + members`,
/// ... So the members' dashes never overlap, and with `gap_px = 0` they
/// tile the curve. A group of one with no gap is a solid line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stripes {
    /// Curves in the group, at least 1.
    pub members: usize,
    /// This curve's place in the group, `0..members`.
    pub member: usize,
    /// Length of one dash, px (at least 1; below, the line is solid).
    pub dash_px: f64,
    /// Gap after each dash, px (0: the dashes tile the curve).
    pub gap_px: f64,
}

impl Stripes {
    /// A solid line.
    pub const SOLID: Stripes = Stripes {
        members: 1,
        member: 0,
        dash_px: 0.0,
        gap_px: 0.0,
    };

    /// Member `member` of `members` coinciding curves, dashes of `dash_px`
    /// with no gap.
    pub fn member(member: usize, members: usize, dash_px: f64) -> Self {
        Stripes {
            members: members.max(1),
            member,
            dash_px,
            gap_px: 0.0,
        }
    }

    /// True when the line is drawn whole.
    pub fn is_solid(&self) -> bool {
        self.members <= 1 && self.gap_px <= 0.0
    }

    /// The pieces `[a, b]` (px from the start, `0 <= a < b <= length_px`)
    /// of a path `length_px` long that this member draws, in order.
    pub fn pieces(&self, length_px: f64) -> Vec<(f64, f64)> {
        if !(length_px.is_finite() && length_px > 0.0) {
            return Vec::new();
        }
        let members = self.members.max(1);
        let gap = if self.gap_px.is_finite() {
            self.gap_px.max(0.0)
        } else {
            0.0
        };
        if self.member >= members {
            return Vec::new();
        }
        if self.is_solid() || !(self.dash_px.is_finite() && self.dash_px >= 1.0) {
            return vec![(0.0, length_px)];
        }
        let step = self.dash_px + gap;
        let period = step * members as f64;
        let mut out = Vec::new();
        let mut start = step * self.member as f64;
        while start < length_px && out.len() < MAX_PIECES {
            out.push((start, (start + self.dash_px).min(length_px)));
            start += period;
        }
        out
    }

    /// The pieces of the segment `a -> b` (data units; `length_px` long on
    /// the page) that this member draws, each as its two end points in data
    /// units (the page is an affine image of the data, so a fraction of the
    /// length is the same fraction in both).
    pub fn segment(&self, a: (f64, f64), b: (f64, f64), length_px: f64) -> Vec<[(f64, f64); 2]> {
        let lerp = |t: f64| (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
        self.pieces(length_px)
            .into_iter()
            .map(|(s, e)| [lerp(s / length_px), lerp(e / length_px)])
            .collect()
    }
}

/// The legend's sample of `members` coinciding curves: the line from `x0`
/// to `x1` (px) cut into dashes of `(x1 - x0) / (2 members)` px (at least
/// 2, the last one cut at `x1`) that take the members' colours in turn, as
/// `(start, end, member)`; none for no members. The one swatch of every
/// legend that lists equal curves (omnicap-plot's legend panel,
/// omnicap-sim's sweep polar plot).
pub fn stripe_swatch(x0: i32, x1: i32, members: usize) -> Vec<(i32, i32, usize)> {
    let mut out = Vec::new();
    if members == 0 {
        return out;
    }
    let twice = i32::try_from(members).unwrap_or(i32::MAX).saturating_mul(2);
    let dash = ((x1 - x0) / twice).max(2);
    let mut x = x0;
    while x < x1 {
        let end = (x + dash).min(x1);
        out.push((x, end, out.len() % members));
        x = end;
    }
    out
}

/// Sector `j` of `n` of a disk of radius `r_px` about the origin, from the
/// top clockwise, as a polygon in pixel offsets (for a marker shared by `n`
/// coinciding series: one sector in each one's colour). With `n = 1`, the
/// whole disk.
pub fn sector_offsets(r_px: i32, j: usize, n: usize) -> Vec<(i32, i32)> {
    let n = n.max(1);
    let (t0, t1) = (
        std::f64::consts::TAU * j as f64 / n as f64,
        std::f64::consts::TAU * (j + 1) as f64 / n as f64,
    );
    let steps = 24 / n.min(24) + 1;
    let r = f64::from(r_px);
    let mut pts = if n == 1 { Vec::new() } else { vec![(0, 0)] };
    for s in 0..=steps {
        let t = t0 + (t1 - t0) * s as f64 / steps as f64;
        pts.push(((r * t.sin()).round() as i32, (-r * t.cos()).round() as i32));
    }
    pts
}

/// `head` followed by `names` joined by `" = "`, in lines of at most
/// `width` characters where the names allow (a line breaks after an `=`;
/// a name longer than the width gets a line of its own): the legend rows
/// of a [`Coincidence`].
pub fn join_wrapped(head: &str, names: &[&str], width: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = head.to_string();
    for (k, name) in names.iter().enumerate() {
        let piece = if k + 1 < names.len() {
            format!("{name} =")
        } else {
            (*name).to_string()
        };
        let sep = usize::from(!line.is_empty());
        if !line.is_empty() && line.chars().count() + sep + piece.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(&piece);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// `1, 2, 3, 5, 6` as `"1-3, 5, 6"` (the indices plus `offset`): the
/// points of a [`Coincidence`] in a legend.
pub(crate) fn ranges(points: &[usize], offset: usize) -> String {
    let mut parts: Vec<String> = Vec::new();
    let mut i = 0;
    while i < points.len() {
        let mut j = i;
        while j + 1 < points.len() && points[j + 1] == points[j] + 1 {
            j += 1;
        }
        let (a, b) = (points[i] + offset, points[j] + offset);
        parts.push(match j - i {
            0 => format!("{a}"),
            1 => format!("{a}, {b}"),
            _ => format!("{a}\u{2013}{b}"),
        });
        i = j + 1;
    }
    parts.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The legend's swatch tiles its line with dashes in the members'
    /// colours in turn: the plot legend's 24 px for 3 curves (dashes of
    /// 4 px), the sweep legend's 28 px for 2 (7 px), the least dash 2 px,
    /// nothing for no curves.
    #[test]
    fn the_swatch_tiles_its_line_in_turn() {
        let three = stripe_swatch(10, 34, 3);
        assert_eq!(three.len(), 6);
        assert_eq!(three[0], (10, 14, 0));
        assert_eq!(three[4], (26, 30, 1));
        assert_eq!(three[5], (30, 34, 2));
        for w in three.windows(2) {
            assert_eq!(w[0].1, w[1].0, "{three:?}");
        }
        assert_eq!(
            stripe_swatch(12, 40, 2),
            [(12, 19, 0), (19, 26, 1), (26, 33, 0), (33, 40, 1)]
        );
        let many = stripe_swatch(0, 5, 9);
        assert_eq!(many, [(0, 2, 0), (2, 4, 1), (4, 5, 2)]);
        assert!(stripe_swatch(0, 28, 0).is_empty());
        assert!(stripe_swatch(28, 0, 2).is_empty());
    }

    #[test]
    fn same_value_is_equality_up_to_rounding() {
        assert!(same_value(0.408, 0.408));
        assert!(same_value(0.1 + 0.2, 0.3));
        assert!(!same_value(0.408, 0.4085));
        assert!(!same_value(f64::NAN, f64::NAN));
        assert!(same_value(40692.0, 40692.0));
        assert!(!same_value(40692.0, 40693.0));
    }

    #[test]
    fn groups_follow_the_first_member() {
        let a = [1.0, 2.0];
        let b = [1.0, 2.5];
        let keys: Vec<Option<&[f64]>> = vec![Some(&a), Some(&b), Some(&a), None, Some(&b)];
        assert_eq!(coinciding_groups(&keys), vec![vec![0, 2], vec![1, 4]]);
        // keys of other lengths never coincide
        let c = [1.0];
        let keys: Vec<Option<&[f64]>> = vec![Some(&a), Some(&c)];
        assert_eq!(coinciding_groups(&keys), vec![vec![0], vec![1]]);
    }

    #[test]
    fn coincidences_count_points_per_group() {
        let s0 = [1.0, 2.0, 3.0, 4.0];
        let s1 = [1.0, 2.0, 3.5, 4.0];
        let s2 = [0.5, 2.0, 3.0];
        let c = coincidences(&[&s0, &s1, &s2]);
        let row = |series: Vec<usize>, points: Vec<usize>| Coincidence { series, points };
        assert_eq!(
            c,
            vec![
                row(vec![0, 1], vec![0, 3]),
                row(vec![0, 1, 2], vec![1]),
                row(vec![0, 2], vec![2]),
            ]
        );
        assert!(coincidences(&[&s0]).is_empty());
    }

    #[test]
    fn members_dashes_tile_the_path_without_overlap() {
        for members in 1..=5 {
            let len = 173.0;
            let mut all: Vec<(f64, f64)> = (0..members)
                .flat_map(|j| Stripes::member(j, members, 9.0).pieces(len))
                .collect();
            all.sort_by(|a, b| a.0.total_cmp(&b.0));
            assert_eq!(all[0].0, 0.0);
            for w in all.windows(2) {
                assert!((w[0].1 - w[1].0).abs() < 1e-9, "{members}: {w:?}");
            }
            assert_eq!(all.last().unwrap().1, len);
            if members > 1 {
                // each member draws something, and not all of the path
                for j in 0..members {
                    let p = Stripes::member(j, members, 9.0).pieces(len);
                    let drawn: f64 = p.iter().map(|(a, b)| b - a).sum();
                    assert!(drawn > 0.0 && drawn < len, "{j} of {members}: {drawn}");
                }
            }
        }
        assert_eq!(Stripes::SOLID.pieces(10.0), vec![(0.0, 10.0)]);
        assert!(Stripes::SOLID.pieces(0.0).is_empty());
        assert!(Stripes::member(3, 2, 5.0).pieces(10.0).is_empty());
    }

    #[test]
    fn gaps_leave_room_between_dashes() {
        let s = Stripes {
            members: 2,
            member: 1,
            dash_px: 4.0,
            gap_px: 2.0,
        };
        assert_eq!(s.pieces(20.0), vec![(6.0, 10.0), (18.0, 20.0)]);
        let seg = s.segment((0.0, 0.0), (2.0, 0.0), 20.0);
        assert_eq!(
            seg,
            vec![[(0.6, 0.0), (1.0, 0.0)], [(1.8, 0.0), (2.0, 0.0)]]
        );
    }

    #[test]
    fn names_wrap_at_the_width() {
        let names = ["paper", "capsule", "cop", "ds", "cop+ds"];
        assert_eq!(
            join_wrapped("", &names, 80),
            vec!["paper = capsule = cop = ds = cop+ds"]
        );
        let lines = join_wrapped("", &names, 20);
        assert!(lines.iter().all(|l| l.chars().count() <= 20), "{lines:?}");
        assert_eq!(lines.join(" "), "paper = capsule = cop = ds = cop+ds");
        let lines = join_wrapped("equal at N = 1:", &names, 24);
        assert_eq!(lines[0], "equal at N = 1: paper =");
        assert!(lines.iter().all(|l| l.chars().count() <= 24), "{lines:?}");
    }

    #[test]
    fn ranges_compress_runs() {
        assert_eq!(ranges(&[0, 1, 2, 4, 6, 7], 1), "1\u{2013}3, 5, 7, 8");
        assert_eq!(ranges(&[3], 0), "3");
        assert_eq!(ranges(&[], 0), "");
    }
}
