//! LAMMPS's `RanMars` (Marsaglia's RANMAR, `src/random_mars.cpp`): the generator of the
//! `random()` and `normal()` functions of equal-style formulas (one per deck, created with the
//! seed of the first call; doc `variable.rst`, "Math functions").

/// Marsaglia's RANMAR with the arithmetic of LAMMPS's `RanMars`, so that a seed gives LAMMPS's
/// numbers: the equal-style `random()` and `normal()`, and the random picks of `create_atoms`,
/// `delete_atoms` and `set`.
#[derive(Clone, Debug, PartialEq)]
pub struct RanMars {
    u: [f64; 98],
    i97: usize,
    j97: usize,
    c: f64,
    cd: f64,
    cm: f64,
    /// the second Gaussian deviate of the last pair, kept for the next call
    second: Option<f64>,
}

impl RanMars {
    /// LAMMPS: "Invalid seed for Marsaglia random # generator" unless 0 < seed <= 900000000.
    pub fn new(seed: i32) -> Result<RanMars, String> {
        if seed <= 0 || seed > 900_000_000 {
            return Err(format!(
                "invalid seed {seed} for the Marsaglia generator: expected 1 .. 900000000"
            ));
        }
        let mut u = [0.0; 98];
        let ij = (seed - 1) / 30082;
        let kl = (seed - 1) - 30082 * ij;
        let (mut i, mut j) = ((ij / 177) % 177 + 2, ij % 177 + 2);
        let (mut k, mut l) = ((kl / 169) % 178 + 1, kl % 169);
        for slot in u.iter_mut().skip(1) {
            let mut s = 0.0;
            let mut t = 0.5;
            for _ in 0..24 {
                let m = ((i * j) % 179) * k % 179;
                i = j;
                j = k;
                k = m;
                l = (53 * l + 1) % 169;
                if (l * m) % 64 >= 32 {
                    s += t;
                }
                t *= 0.5;
            }
            *slot = s;
        }
        let mut r = RanMars {
            u,
            i97: 97,
            j97: 33,
            c: 362436.0 / 16777216.0,
            cd: 7654321.0 / 16777216.0,
            cm: 16777213.0 / 16777216.0,
            second: None,
        };
        r.uniform();
        Ok(r)
    }

    /// A uniform deviate in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        let mut uni = self.u[self.i97] - self.u[self.j97];
        if uni < 0.0 {
            uni += 1.0;
        }
        self.u[self.i97] = uni;
        self.i97 -= 1;
        if self.i97 == 0 {
            self.i97 = 97;
        }
        self.j97 -= 1;
        if self.j97 == 0 {
            self.j97 = 97;
        }
        self.c -= self.cd;
        if self.c < 0.0 {
            self.c += self.cm;
        }
        uni -= self.c;
        if uni < 0.0 {
            uni += 1.0;
        }
        uni
    }

    /// Mark `target` of `n` items at random (LAMMPS `RanMars::select_subset`, one process):
    /// passes over an "active" set flip each item with probability `thresh` = the flips still
    /// wanted over the set's size, clamped to [0.01, 0.99]; a pass adds marks while there are
    /// too few and removes them while there are too many. Each pass walks only the items of the
    /// set it flips from, and the next pass's sets are made of the items of that walk, in walk
    /// order, as LAMMPS's linked lists are; so the same seed marks the same items as LAMMPS.
    /// `target` must be at most `n`.
    pub fn select_subset(&mut self, target: usize, n: usize) -> Vec<bool> {
        let target = target.min(n);
        let mut mark = vec![false; n];
        // the two active sets: [0] unmarked items a pass may add, [1] marked items it may remove
        let mut active: [Vec<usize>; 2] = [(0..n).collect(), Vec::new()];
        let mut nmark = 0usize;
        while nmark != target {
            let add = target > nmark;
            let set = usize::from(!add);
            let want = if add { target - nmark } else { nmark - target };
            if active[set].is_empty() {
                // cannot happen with target <= n (a pass that overshoots leaves the items it
                // flipped to walk back); stop rather than loop for ever as LAMMPS would
                break;
            }
            let thresh = (want as f64 / active[set].len() as f64).clamp(0.01, 0.99);
            let mut next: [Vec<usize>; 2] = [Vec::new(), Vec::new()];
            let mut nflip = 0;
            for &i in &active[set] {
                if self.uniform() < thresh {
                    mark[i] = add;
                    nflip += 1;
                }
                next[usize::from(mark[i])].push(i);
            }
            active = next;
            if add {
                nmark += nflip;
            } else {
                nmark -= nflip;
            }
        }
        mark
    }

    /// A standard Gaussian deviate (polar Box-Muller, two per pair of accepted draws).
    pub fn gaussian(&mut self) -> f64 {
        if let Some(s) = self.second.take() {
            return s;
        }
        loop {
            let v1 = 2.0 * self.uniform() - 1.0;
            let v2 = 2.0 * self.uniform() - 1.0;
            let rsq = v1 * v1 + v2 * v2;
            if rsq < 1.0 && rsq != 0.0 {
                let fac = (-2.0 * rsq.ln() / rsq).sqrt();
                self.second = Some(v1 * fac);
                return v2 * fac;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // select_subset ends with exactly the target marked, for small and large sets, targets
    // near 0, near n and in between (the passes that add and those that remove), and n = 0.
    #[test]
    fn select_subset_marks_exactly_the_target() {
        let mut r = RanMars::new(4321).unwrap();
        for n in [0usize, 1, 2, 7, 100, 1000, 5000] {
            for target in [0, 1, n / 3, n / 2, n.saturating_sub(1), n] {
                let m = r.select_subset(target, n);
                assert_eq!(m.len(), n);
                assert_eq!(m.iter().filter(|&&b| b).count(), target.min(n), "n {n}");
            }
        }
    }
}
