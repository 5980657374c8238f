//! Inverse kinematics: damped least squares with adaptive (Levenberg–
//! Marquardt) damping on the chain's geometric Jacobian, joint limits by
//! clamping with an active set, and seeded random restarts.
//!
//! Why this method: a 7-joint arm is redundant, so the Jacobian is wide
//! (6×7) and loses rank near singular configurations (the PR2's wrist and
//! elbow pass through them in ordinary reaches). Plain Gauss–Newton steps
//! blow up there; damped least squares `dq = Jᵀ (J Jᵀ + λ I)⁻¹ e` stays
//! bounded. The damping follows Sugihara's rule (IEEE T-RO 2011,
//! "Solvability-unconcerned inverse kinematics by the Levenberg–Marquardt
//! method"): `λ = c · E + λ₀` with `E = ½ eᵀ e` the weighted squared error,
//! so it is large far from the target (short, safe steps) and vanishes near
//! it (Gauss–Newton's quadratic convergence at the end), and `c` adapts:
//! a step that does not lower `E` is rejected and retried with 4× the
//! damping, an accepted one halves it. The dual form `Jᵀ (J Jᵀ + λ I)⁻¹`
//! needs only a 6×6 Cholesky on the stack whatever the chain's length, so
//! the inner loop allocates nothing (the per-solve buffers are allocated
//! once).
//!
//! Joint limits: a step is clamped into the limits; a joint already at a
//! limit that the step pushes further out is frozen (its column removed)
//! and the step recomputed, so the other joints take up the motion instead
//! of the clamped step wasting the iteration. Unlimited rotations are
//! wrapped into (-pi, pi].
//!
//! Full-pose errors are `[p_t - p; w · r]` with `r` the rotation vector of
//! `R_target · R_currentᵀ`; the rotation weight `w` (metres per radian) puts
//! a radian of orientation error on the scale of a link length, which is
//! what keeps position and orientation converging together.
//!
//! A solve iterates from the seed, then from up to `restarts` random
//! configurations within the limits drawn from the engine's `Rng` (so a
//! seeded run is reproducible). It stops as soon as the error is 100 times
//! below the tolerances (1e-4 m and 1e-3 rad for the defaults), so the
//! answer is robust, not borderline. An attempt that stalls (no damping
//! lowers the error, or the error has not halved in the last 5 steps: a
//! local minimum, usually against a joint limit) gives up early; one that
//! ends within the tolerances without reaching the tight bound still
//! counts. A target farther from the chain's first joint than its reach
//! (`Chain::reach`), or in pose mode one whose last joint (the PR2's wrist)
//! would be out of reach (`Chain::pose_within_reach`), is refused before
//! any iteration. The work is bounded by
//! `(1 + restarts) · max_iters` iterations of at most 8 damping retries.
//!
//! The attempt from the seed uses no random numbers, so its outcome is a
//! function of the chain, the base, the target, the seed and the options;
//! the solver remembers the last [`FIRST_ATTEMPTS`] of them per thread
//! (unless `IkOptions::remember` is off).
//! Projection asks the same question again and again (`blocking` in every
//! stored world of a pick-up, where the robot has not moved), and a hit
//! skips the attempt without changing the answer or the random stream: a
//! remembered failure goes straight to the restarts, drawing what it drew
//! before.

use crate::kinematics::chain::Chain;
use crate::pose::Pose;
use envision_interpreter::library::system::Rng;
use rapier3d::glamx::{DQuat, DVec3};
use rapier3d::na::{Matrix6, Vector6};
use std::cell::RefCell;
use std::collections::VecDeque;
use std::f64::consts::PI;

/// What the solver must match.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum IkMode {
    /// The tip's origin only.
    Position,
    /// Origin and orientation.
    Pose,
}

/// Tolerances and effort.
#[derive(Clone, Debug)]
pub struct IkOptions {
    /// Position or full pose.
    pub mode: IkMode,
    /// Largest accepted distance of the tip from the target, metres.
    pub pos_tol: f64,
    /// Largest accepted rotation angle between tip and target, radians
    /// (ignored in position mode).
    pub rot_tol: f64,
    /// Iterations per attempt.
    pub max_iters: usize,
    /// Random restarts after the attempt from the seed.
    pub restarts: usize,
    /// Look the attempt from the seed up in the thread's cache of them,
    /// and add it there (see the module's doc; off for measuring the
    /// solver's own work).
    pub remember: bool,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            mode: IkMode::Pose,
            pos_tol: 0.01,
            rot_tol: 0.1,
            max_iters: 100,
            remember: true,
            restarts: 8,
        }
    }
}

/// A configuration that reaches the target.
#[derive(Clone, Debug)]
pub struct IkSolution {
    /// One value per chain variable, within the limits (unlimited
    /// rotations in (-pi, pi]).
    pub q: Vec<f64>,
    /// Distance of the tip from the target, metres.
    pub pos_err: f64,
    /// Rotation angle between tip and target, radians (measured in
    /// position mode too, but not bounded there).
    pub rot_err: f64,
}

/// Work done by a solve (for benchmarks and tuning).
#[derive(Clone, Copy, Debug, Default)]
pub struct IkStats {
    /// Attempts started (1 + restarts used).
    pub attempts: usize,
    /// Iterations (Jacobian evaluations) over all attempts.
    pub iters: usize,
    /// Forward kinematics evaluations.
    pub fk: usize,
}

/// Metres per radian: the weight of orientation error against position.
const ROT_WEIGHT: f64 = 0.3;
/// The damping factor `c` starts here, halves on an accepted step (down to
/// `C_MIN`) and quadruples on a rejected one.
const C_START: f64 = 0.01;
/// Floor of `c`.
const C_MIN: f64 = 1e-3;
/// Floor of the damping (m²), keeps `J Jᵀ + λ I` positive definite.
const LAMBDA_MIN: f64 = 1e-9;
/// Convergence target relative to the tolerances.
const TIGHT: f64 = 0.01;
/// An attempt whose error has not halved over this many accepted steps is
/// in a local minimum (usually pressed against a limit): a restart is
/// cheaper than waiting (measured: 5 keeps the success rate and cuts the
/// iterations of a failed attempt from 100 to about 10).
const STALL_WINDOW: usize = 5;
/// A seed joint exactly at a limit has a one-sided gradient that clamping
/// wastes steps on (the PR2's zero configuration has the elbow and wrist at
/// their limits, arm stretched: singular as well). Unless the seed already
/// reaches, such joints start this fraction of their range inside
/// (measured on 20,000 targets from the zero seed: attempts per solve 1.68
/// → 1.45, forward kinematics 18.8 → 16.0, same success).
const SEED_INSET: f64 = 0.2;

/// Solve for `target` (world frame) starting from `seed` (then random
/// restarts drawn from `rng` within the limits). Only solutions within
/// the tolerances and the limits.
pub fn solve(
    chain: &Chain,
    base_world: &Pose,
    target: &Pose,
    seed: &[f64],
    opts: &IkOptions,
    rng: &mut Rng,
) -> Option<IkSolution> {
    solve_with_stats(
        chain,
        base_world,
        target,
        seed,
        opts,
        rng,
        &mut IkStats::default(),
    )
}

/// How many first-attempt outcomes a thread remembers.
pub const FIRST_ATTEMPTS: usize = 64;

/// What a first attempt depends on, as bits: the chain's digest, the base
/// and target poses, the options and the seed.
type FirstKey = Vec<u64>;

thread_local! {
    /// The last first-attempt outcomes of this thread, most recent last
    /// (a cache of a pure function: per thread, so no lock; bounded).
    static FIRST: RefCell<VecDeque<(FirstKey, Option<IkSolution>)>> =
        const { RefCell::new(VecDeque::new()) };
    /// How many first attempts this thread answered from [`FIRST`].
    static FIRST_HITS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// How many first attempts this thread has answered from its cache (for
/// tests and benchmarks).
pub fn first_attempt_hits() -> usize {
    FIRST_HITS.get()
}

fn first_key(
    chain: &Chain,
    base: &Pose,
    target: &Pose,
    seed: &[f64],
    opts: &IkOptions,
) -> FirstKey {
    let pose = |p: &Pose| [p.t.x, p.t.y, p.t.z, p.q.x, p.q.y, p.q.z, p.q.w];
    let mut k = Vec::with_capacity(20 + seed.len());
    k.push(chain.digest);
    k.extend(pose(base).iter().chain(&pose(target)).map(|x| x.to_bits()));
    k.push(opts.mode as u64);
    k.push(opts.pos_tol.to_bits());
    k.push(opts.rot_tol.to_bits());
    k.push(opts.max_iters as u64);
    k.extend(seed.iter().map(|x| x.to_bits()));
    k
}

/// [`solve`], counting the work into `stats`.
pub fn solve_with_stats(
    chain: &Chain,
    base_world: &Pose,
    target: &Pose,
    seed: &[f64],
    opts: &IkOptions,
    rng: &mut Rng,
    stats: &mut IkStats,
) -> Option<IkSolution> {
    let n = chain.dof();
    if !target.t.is_finite() || !target.q.is_finite() {
        return None;
    }
    let possible = match opts.mode {
        IkMode::Position => chain.within_reach(base_world, target.t, opts.pos_tol),
        IkMode::Pose => chain.pose_within_reach(base_world, target, opts.pos_tol, opts.rot_tol),
    };
    if !possible {
        return None;
    }
    let target = Pose::new(target.t, target.q);
    let mut w = Work::new(chain, n);
    let key = opts
        .remember
        .then(|| first_key(chain, base_world, &target, seed, opts));
    let known = key.as_ref().and_then(|k| {
        FIRST.with_borrow_mut(|c| {
            let i = c.iter().position(|(e, _)| e == k)?;
            let hit = c.remove(i)?;
            FIRST_HITS.set(FIRST_HITS.get() + 1);
            let out = hit.1.clone();
            c.push_back(hit);
            Some(out)
        })
    });
    for attempt in 0..=opts.restarts {
        if attempt == 0 {
            match &known {
                Some(Some(s)) => return Some(s.clone()),
                Some(None) => continue,
                None => {}
            }
        }
        stats.attempts += 1;
        if attempt == 0 {
            for k in 0..n {
                w.q[k] = seed
                    .get(k)
                    .copied()
                    .filter(|v| v.is_finite())
                    .unwrap_or(0.0);
            }
        } else {
            for k in 0..n {
                w.q[k] = random_value(chain, k, rng);
            }
        }
        chain.normalize(&mut w.q);
        let found = w.run(chain, base_world, &target, opts, attempt == 0, stats);
        if attempt == 0 {
            if let Some(k) = key.clone() {
                FIRST.with_borrow_mut(|c| {
                    if c.len() >= FIRST_ATTEMPTS {
                        c.pop_front();
                    }
                    c.push_back((k, found.clone()));
                });
            }
        }
        if found.is_some() {
            return found;
        }
    }
    None
}

/// A configuration drawn uniformly within the chain's limits (what the
/// restarts start from; benches and tests draw FK targets from it too).
pub fn random_configuration(chain: &Chain, rng: &mut Rng) -> Vec<f64> {
    (0..chain.dof())
        .map(|k| random_value(chain, k, rng))
        .collect()
}

/// A value of variable `k` uniform within its limits (an unlimited
/// rotation within (-pi, pi], an unlimited translation within ±1 m).
fn random_value(chain: &Chain, k: usize, rng: &mut Rng) -> f64 {
    let (lo, hi) = (chain.lower[k], chain.upper[k]);
    let u = rng.float();
    if lo.is_finite() && hi.is_finite() {
        lo + (hi - lo) * u
    } else if chain.continuous[k] {
        -PI + 2.0 * PI * u
    } else if lo.is_finite() {
        lo + u
    } else if hi.is_finite() {
        hi - u
    } else {
        2.0 * u - 1.0
    }
}

/// The rotation vector (axis × angle, angle in [0, pi]) of `q`.
pub fn rotation_vector(q: DQuat) -> DVec3 {
    let q = if q.w < 0.0 { -q } else { q };
    let v = DVec3::new(q.x, q.y, q.z);
    let s = v.length();
    if s < 1e-12 {
        return 2.0 * v;
    }
    let angle = 2.0 * s.atan2(q.w);
    v * (angle / s)
}

/// Per-solve buffers.
struct Work {
    q: Vec<f64>,
    q_try: Vec<f64>,
    frames: Vec<(DVec3, DVec3)>,
    cols: Vec<[f64; 6]>,
    frozen: Vec<bool>,
}

/// The weighted error vector, the position error and the rotation angle.
#[inline]
fn error(tip: &Pose, target: &Pose, mode: IkMode) -> ([f64; 6], f64, f64) {
    let dp = target.t - tip.t;
    let r = rotation_vector(target.q * tip.q.conjugate());
    let (pe, re) = (dp.length(), r.length());
    let e = match mode {
        IkMode::Pose => [
            dp.x,
            dp.y,
            dp.z,
            ROT_WEIGHT * r.x,
            ROT_WEIGHT * r.y,
            ROT_WEIGHT * r.z,
        ],
        IkMode::Position => [dp.x, dp.y, dp.z, 0.0, 0.0, 0.0],
    };
    (e, pe, re)
}

/// `J Jᵀ` over the columns not frozen.
fn gram(cols: &[[f64; 6]], frozen: &[bool]) -> Matrix6<f64> {
    // The upper triangle only: entry (i, j) sums the same products in
    // the same order as (j, i), so mirroring it gives the same matrix.
    let mut g = [[0.0f64; 6]; 6];
    for (c, _) in cols.iter().zip(frozen).filter(|(_, f)| !**f) {
        for j in 0..6 {
            let cj = c[j];
            for i in 0..=j {
                g[j][i] += c[i] * cj;
            }
        }
    }
    Matrix6::from_fn(|i, j| if i <= j { g[j][i] } else { g[i][j] })
}

#[inline]
fn half_sq(e: &[f64; 6]) -> f64 {
    0.5 * e.iter().map(|x| x * x).sum::<f64>()
}

impl Work {
    fn new(chain: &Chain, n: usize) -> Work {
        Work {
            q: vec![0.0; n],
            q_try: vec![0.0; n],
            frames: vec![(DVec3::ZERO, DVec3::ZERO); chain.segs.len()],
            cols: vec![[0.0; 6]; n],
            frozen: vec![false; n],
        }
    }

    /// Move the joints that sit exactly at a limit [`SEED_INSET`] of their
    /// range inside; were there any?
    fn off_limits(&mut self, chain: &Chain) -> bool {
        let mut moved = false;
        for (k, v) in self.q.iter_mut().enumerate() {
            let (lo, hi) = (chain.lower[k], chain.upper[k]);
            if lo.is_finite() && hi.is_finite() && lo < hi {
                let d = SEED_INSET * (hi - lo);
                if *v <= lo + 1e-9 {
                    *v = lo + d;
                    moved = true;
                } else if *v >= hi - 1e-9 {
                    *v = hi - d;
                    moved = true;
                }
            }
        }
        moved
    }

    /// One attempt from `self.q`; with `from_seed`, joints sitting exactly
    /// at a limit are first moved inside unless the seed already reaches.
    fn run(
        &mut self,
        chain: &Chain,
        base: &Pose,
        target: &Pose,
        opts: &IkOptions,
        from_seed: bool,
        stats: &mut IkStats,
    ) -> Option<IkSolution> {
        let n = self.q.len();
        let pose_mode = opts.mode == IkMode::Pose;
        let ok = |pe: f64, re: f64, scale: f64| {
            pe <= opts.pos_tol * scale && (!pose_mode || re <= opts.rot_tol * scale)
        };
        let mut tip = chain.frames(base, &self.q, &mut self.frames);
        stats.fk += 1;
        let (mut e, mut pe, mut re) = error(&tip, target, opts.mode);
        let mut big_e = half_sq(&e);
        if from_seed && !ok(pe, re, TIGHT) && self.off_limits(chain) {
            tip = chain.frames(base, &self.q, &mut self.frames);
            stats.fk += 1;
            (e, pe, re) = error(&tip, target, opts.mode);
            big_e = half_sq(&e);
        }
        let mut c = C_START;
        let mut hist_e = big_e;
        let mut it = 0usize;
        for _ in 0..opts.max_iters {
            if ok(pe, re, TIGHT) {
                break;
            }
            stats.iters += 1;
            // The Jacobian, one column per variable (mimic segments add into
            // their source's column).
            for col in self.cols.iter_mut() {
                *col = [0.0; 6];
            }
            for (s, &(o, a)) in chain.segs.iter().zip(&self.frames) {
                let col = &mut self.cols[s.var];
                let (lin, ang) = if s.prismatic {
                    (a, DVec3::ZERO)
                } else {
                    (a.cross(tip.t - o), a)
                };
                let m = s.mult;
                col[0] += m * lin.x;
                col[1] += m * lin.y;
                col[2] += m * lin.z;
                if pose_mode {
                    col[3] += m * ROT_WEIGHT * ang.x;
                    col[4] += m * ROT_WEIGHT * ang.y;
                    col[5] += m * ROT_WEIGHT * ang.z;
                }
            }
            self.frozen.iter_mut().for_each(|f| *f = false);
            let mut jjt_stale = true;
            let mut jjt = Matrix6::<f64>::zeros();
            let mut accepted = false;
            // Damping retries: a rejected step is retried with more damping.
            for _ in 0..8 {
                let lambda = c * big_e + LAMBDA_MIN;
                // Active set: recompute with the joints frozen that sit at a
                // limit and would be pushed beyond it.
                let mut dq_ok = false;
                for _ in 0..3 {
                    if jjt_stale {
                        jjt = gram(&self.cols, &self.frozen);
                        jjt_stale = false;
                    }
                    let mut a = jjt;
                    for i in 0..6 {
                        a[(i, i)] += lambda;
                    }
                    let Some(ch) = a.cholesky() else { break };
                    let y = ch.solve(&Vector6::from_column_slice(&e));
                    let mut newly = false;
                    for k in 0..n {
                        let dq = if self.frozen[k] {
                            0.0
                        } else {
                            Vector6::from_column_slice(&self.cols[k]).dot(&y)
                        };
                        let v = self.q[k] + dq;
                        if !chain.continuous[k]
                            && ((v < chain.lower[k] && self.q[k] <= chain.lower[k] + 1e-9)
                                || (v > chain.upper[k] && self.q[k] >= chain.upper[k] - 1e-9))
                        {
                            self.frozen[k] = true;
                            newly = true;
                        }
                        self.q_try[k] = v;
                    }
                    dq_ok = true;
                    if !newly {
                        break;
                    }
                    jjt_stale = true;
                }
                if !dq_ok {
                    break;
                }
                chain.normalize(&mut self.q_try);
                let t = chain.frames(base, &self.q_try, &mut self.frames);
                stats.fk += 1;
                let (e2, pe2, re2) = error(&t, target, opts.mode);
                let big_e2 = half_sq(&e2);
                if big_e2 < big_e {
                    std::mem::swap(&mut self.q, &mut self.q_try);
                    tip = t;
                    (e, pe, re, big_e) = (e2, pe2, re2, big_e2);
                    c = (c * 0.5).max(C_MIN);
                    accepted = true;
                    break;
                }
                c *= 4.0;
            }
            if !accepted {
                // Stalled: no damping lowers the error any more.
                break;
            }
            it += 1;
            if it.is_multiple_of(STALL_WINDOW) {
                if big_e > 0.5 * hist_e {
                    break;
                }
                hist_e = big_e;
            }
        }
        if ok(pe, re, 1.0) && chain.within_limits(&self.q, 1e-9) {
            Some(IkSolution {
                q: self.q.clone(),
                pos_err: pe,
                rot_err: re,
            })
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::chain::tests::kb_pr2;

    fn arm() -> Chain {
        Chain::new(&kb_pr2(), "torso_lift_link", "r_gripper_tool_frame").unwrap()
    }

    fn random_q(c: &Chain, rng: &mut Rng) -> Vec<f64> {
        random_configuration(c, rng)
    }

    /// Success rate over `n` targets from FK of random configurations.
    fn success_rate(c: &Chain, mode: IkMode, n: usize) -> (usize, IkStats) {
        let mut gen = Rng::seeded(17);
        let mut rng = Rng::seeded(5);
        let base = Pose::from_xyz(-1.0, 0.0, 0.8);
        let opts = IkOptions {
            mode,
            ..IkOptions::default()
        };
        let zero = vec![0.0; c.dof()];
        let mut stats = IkStats::default();
        let mut ok = 0;
        for _ in 0..n {
            let q = random_q(c, &mut gen);
            let target = c.tip_pose(&base, &q);
            if let Some(s) = solve_with_stats(c, &base, &target, &zero, &opts, &mut rng, &mut stats)
            {
                let got = c.tip_pose(&base, &s.q);
                assert!(got.distance(&target) <= opts.pos_tol + 1e-12);
                if mode == IkMode::Pose {
                    assert!(got.angle_to(&target) <= opts.rot_tol + 1e-9);
                }
                assert!(c.within_limits(&s.q, 0.0));
                for (k, v) in s.q.iter().enumerate() {
                    if c.continuous[k] {
                        assert!(*v > -PI && *v <= PI);
                    }
                }
                ok += 1;
            }
        }
        (ok, stats)
    }

    #[test]
    fn remembered_first_attempts_change_no_answer_and_no_random_draw() {
        let c = arm();
        let base = Pose::from_xyz(-1.0, 0.0, 0.8);
        let opts = IkOptions::default();
        let plain_opts = IkOptions {
            remember: false,
            ..IkOptions::default()
        };
        let mut gen = Rng::seeded(23);
        // Targets each asked three times, from seeds that reach at once and
        // from seeds that need restarts (and one out of reach), mixed with
        // the other arm's chain (a different digest).
        let other = Chain::new(&kb_pr2(), "torso_lift_link", "l_gripper_tool_frame").unwrap();
        assert_ne!(c.digest, other.digest);
        let mut asks = Vec::new();
        for _ in 0..12 {
            let q = random_q(&c, &mut gen);
            let target = c.tip_pose(&base, &q);
            let near: Vec<f64> = q.iter().map(|v| v + 0.05).collect();
            asks.push((target, near));
            asks.push((target, vec![0.0; c.dof()]));
        }
        asks.push((Pose::from_xyz(3.0, 0.0, 0.8), vec![0.0; c.dof()]));
        let asks: Vec<_> = asks.iter().cycle().take(asks.len() * 3).collect();
        let (mut r1, mut r2) = (Rng::seeded(9), Rng::seeded(9));
        let (hits0, mut solved) = (first_attempt_hits(), 0);
        for (k, (target, seed)) in asks.iter().enumerate() {
            let chain = if k % 5 == 4 { &other } else { &c };
            let mut st = IkStats::default();
            let plain = solve_with_stats(chain, &base, target, seed, &plain_opts, &mut r1, &mut st);
            let fast = solve(chain, &base, target, seed, &opts, &mut r2);
            assert_eq!(
                plain.as_ref().map(|s| &s.q),
                fast.as_ref().map(|s| &s.q),
                "ask {k}"
            );
            assert_eq!(r1.float(), r2.float(), "ask {k}: the random streams parted");
            solved += plain.is_some() as usize;
        }
        // Every question was asked three times; those refused before any
        // attempt (out of reach, for the right arm or the left) never look.
        let hits = first_attempt_hits() - hits0;
        assert!(hits > asks.len() / 2, "{hits}");
        assert!(solved > asks.len() / 2, "{solved}");
        // The cache stays bounded.
        assert!(FIRST.with_borrow(|f| f.len()) <= FIRST_ATTEMPTS);
    }

    #[test]
    fn full_pose_success_rate_is_at_least_99_5_percent() {
        let c = arm();
        let n = 1000;
        let (ok, st) = success_rate(&c, IkMode::Pose, n);
        println!("full pose: {ok}/{n}, {:?}", st);
        assert!(ok * 1000 >= n * 995, "{ok}/{n}");
    }

    #[test]
    fn position_success_rate_is_at_least_99_5_percent() {
        let c = arm();
        let n = 1000;
        let (ok, st) = success_rate(&c, IkMode::Position, n);
        println!("position: {ok}/{n}, {:?}", st);
        assert!(ok * 1000 >= n * 995, "{ok}/{n}");
    }

    #[test]
    fn far_targets_are_refused_without_iterating() {
        let c = arm();
        let base = Pose::from_xyz(-1.0, 0.0, 0.8);
        let target = Pose::from_xyz(2.0, 0.0, 0.8);
        let mut st = IkStats::default();
        let r = solve_with_stats(
            &c,
            &base,
            &target,
            &[0.0; 7],
            &IkOptions::default(),
            &mut Rng::seeded(1),
            &mut st,
        );
        assert!(r.is_none());
        assert_eq!(st.iters, 0);
    }

    #[test]
    fn solves_are_deterministic_for_a_seed() {
        let c = arm();
        let base = Pose::IDENTITY;
        let mut gen = Rng::seeded(3);
        let target = c.tip_pose(&base, &random_q(&c, &mut gen));
        // A bad seed (at the limits) so restarts are likely used.
        let seed: Vec<f64> = c
            .upper
            .iter()
            .map(|&u| if u.is_finite() { u } else { 3.0 })
            .collect();
        let a = solve(
            &c,
            &base,
            &target,
            &seed,
            &IkOptions::default(),
            &mut Rng::seeded(9),
        );
        let b = solve(
            &c,
            &base,
            &target,
            &seed,
            &IkOptions::default(),
            &mut Rng::seeded(9),
        );
        assert_eq!(a.map(|s| s.q), b.map(|s| s.q));
    }

    #[test]
    fn seed_at_the_answer_returns_it() {
        let c = arm();
        let base = Pose::IDENTITY;
        let q = [-0.3, 0.2, -0.5, -1.0, 0.5, -0.6, 1.0];
        let target = c.tip_pose(&base, &q);
        let s = solve(
            &c,
            &base,
            &target,
            &q,
            &IkOptions::default(),
            &mut Rng::seeded(1),
        )
        .unwrap();
        assert_eq!(s.q, q.to_vec());
        assert!(s.pos_err < 1e-12);
        // Also when joints sit at their limits (the elbow and wrist at 0).
        let q = [-0.3, 0.2, -0.5, 0.0, 0.5, 0.0, 1.0];
        assert_eq!(c.upper[3], 0.0);
        let target = c.tip_pose(&base, &q);
        let s = solve(
            &c,
            &base,
            &target,
            &q,
            &IkOptions::default(),
            &mut Rng::seeded(1),
        )
        .unwrap();
        assert_eq!(s.q, q.to_vec());
    }

    #[test]
    fn reachable_position_with_impossible_orientation_fails_in_pose_mode_only() {
        let c = arm();
        let base = Pose::IDENTITY;
        // At q = 0 the arm is stretched straight forward: that tip position
        // is reached only stretched, so with the gripper turned to point
        // back at the robot it cannot be reached as a pose.
        let straight = c.tip_pose(&base, &[0.0; 7]);
        let t = Pose::new(straight.t, straight.q * DQuat::from_rotation_z(PI));
        let opts = IkOptions::default();
        let pose = solve(&c, &base, &t, &[0.0; 7], &opts, &mut Rng::seeded(2));
        let pos = solve(
            &c,
            &base,
            &t,
            &[0.0; 7],
            &IkOptions {
                mode: IkMode::Position,
                ..opts
            },
            &mut Rng::seeded(2),
        );
        assert!(pose.is_none());
        assert!(pos.is_some());
    }

    /// With the torso (a prismatic joint) the chain has 8 variables.
    #[test]
    fn chain_with_the_torso_solves_too() {
        let c = Chain::new(&kb_pr2(), "base_footprint", "r_gripper_tool_frame").unwrap();
        assert_eq!(c.dof(), 8);
        assert!(c.segs[0].prismatic);
        let (ok, st) = success_rate(&c, IkMode::Pose, 300);
        println!("with torso: {ok}/300, {st:?}");
        assert!(ok >= 298, "{ok}/300");
    }

    #[test]
    fn odd_inputs_do_not_panic() {
        let c = arm();
        let base = Pose::IDENTITY;
        let opts = IkOptions::default();
        let mut rng = Rng::seeded(4);
        let target = c.tip_pose(&base, &[0.1, 0.3, -0.4, -1.2, 0.0, -0.8, 0.0]);
        // A seed of the wrong length is padded with zeros or cut.
        assert!(solve(&c, &base, &target, &[], &opts, &mut rng).is_some());
        assert!(solve(&c, &base, &target, &[0.0; 12], &opts, &mut rng).is_some());
        // A seed with NaN or outside the limits.
        let bad = [f64::NAN, 9.0, -9.0, 9.0, 1e9, -9.0, f64::INFINITY];
        assert!(solve(&c, &base, &target, &bad, &opts, &mut rng).is_some());
        // A target that is not a number.
        let nan = Pose {
            t: DVec3::new(f64::NAN, 0.0, 0.0),
            q: DQuat::IDENTITY,
        };
        assert!(solve(&c, &base, &nan, &[0.0; 7], &opts, &mut rng).is_none());
        // A chain without joints reaches its own tip only.
        let z = Chain::new(&kb_pr2(), "torso_lift_link", "torso_lift_link").unwrap();
        assert!(solve(&z, &base, &Pose::IDENTITY, &[], &opts, &mut rng).is_some());
        let away = Pose::from_xyz(0.1, 0.0, 0.0);
        assert!(solve(&z, &base, &away, &[], &opts, &mut rng).is_none());
    }

    /// The kitchen's PR2 (kb/kitchen.pl: at (-1, 0, 0) facing +y, every
    /// joint at 0): a front grasp of something on the table 0.6 m ahead of
    /// it, in front of its right shoulder, is solved from its current
    /// state; the same 3 m ahead is not.
    #[test]
    fn kitchen_pr2_reaches_a_front_grasp_on_the_table() {
        use crate::world::objects::Model;
        use envision_interpreter::Atom;
        let def = kb_pr2();
        let c = Chain::new(&def, "torso_lift_link", "r_gripper_tool_frame").unwrap();
        let yaw = DQuat::from_rotation_z(PI / 2.0);
        let mut model = Model::new(
            Atom::new("pr2"),
            def,
            Pose::new(DVec3::new(-1.0, 0.0, 0.0), yaw),
        );
        let base = c.base_pose(&model);
        let seed = c.read(&model);
        let opts = IkOptions::default();
        let mut rng = Rng::seeded(1);
        // The right arm is on the +x side of a robot facing +y.
        let grasp = Pose::new(DVec3::new(-0.82, 0.5, 0.8), yaw);
        let s = solve(&c, &base, &grasp, &seed, &opts, &mut rng).expect("reachable");
        c.write(&mut model, &s.q);
        let tool = model.links[c.tip_link];
        assert!(tool.distance(&grasp) <= 0.01 && tool.angle_to(&grasp) <= 0.1);
        assert!(
            s.pos_err <= 1e-4 && s.rot_err <= 1e-3,
            "{} {}",
            s.pos_err,
            s.rot_err
        );
        let far = Pose::new(DVec3::new(-0.82, 3.0, 0.8), yaw);
        assert!(solve(&c, &base, &far, &seed, &opts, &mut rng).is_none());
    }

    #[test]
    fn rotation_vector_of_known_rotations() {
        let r = rotation_vector(DQuat::from_rotation_y(0.7));
        assert!((r - DVec3::new(0.0, 0.7, 0.0)).length() < 1e-12);
        let r = rotation_vector(-DQuat::from_rotation_x(-2.5));
        assert!((r - DVec3::new(-2.5, 0.0, 0.0)).length() < 1e-12);
        assert_eq!(rotation_vector(DQuat::IDENTITY), DVec3::ZERO);
    }
}
