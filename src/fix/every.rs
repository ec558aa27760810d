//! The `Nevery Nrepeat Nfreq` schedule of LAMMPS's averaging fixes (`fix ave/time`, `ave/chunk`,
//! `ave/atom`; doc `fix_ave_time.rst`): on every multiple of Nfreq, the average of the Nrepeat
//! samples taken Nevery steps apart and ending on that step. The first sample is at
//! `nextvalid`: for t = 0, Nevery 10, Nrepeat 5, Nfreq 100, samples at 60 .. 100; with Nrepeat 1
//! the current step itself when it is a multiple of Nfreq (so a run's setup writes step 0).

use crate::error::{Diag, Result};
use crate::input::args::Args;
use crate::pointers::Pointers;

#[derive(Clone, Debug, PartialEq, Default)]
pub struct Every {
    pub nevery: i64,
    pub nrepeat: i64,
    pub nfreq: i64,
    /// `fix ave/time start S`: no output before step S
    pub start: i64,
    /// the next step that takes a sample
    pub nvalid: i64,
    pub nvalid_last: i64,
    /// samples taken in the current window
    pub irepeat: i64,
}

/// Where a sample falls in its window.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Sample {
    /// the window's first sample: the sums start from zero
    pub first: bool,
    /// the window's last sample, on the multiple of Nfreq: the average is made and written
    pub last: bool,
}

impl Every {
    /// The three integers at `a[0..3]`, with LAMMPS's checks ("Illegal fix ave/time nevery
    /// value", "Inconsistent fix ave/time nevery/nrepeat/nfreq values").
    pub fn parse(a: &Args, step: i64) -> Result<Every> {
        let nevery = a.int_min(0, 1, "Nevery (a positive step count)")?;
        let nrepeat = a.int_min(1, 1, "Nrepeat (a positive sample count)")?;
        let nfreq = a.int_min(2, 1, "Nfreq (a positive step count)")?;
        if nfreq % nevery != 0 || nrepeat.checked_mul(nevery).is_none_or(|m| m > nfreq) {
            return Err(Diag::new(format!(
                "inconsistent Nevery/Nrepeat/Nfreq {nevery} {nrepeat} {nfreq}: Nfreq must be a multiple of Nevery and at least Nrepeat x Nevery"
            ))
            .word(a.w[2].text.clone()));
        }
        Ok(Every::new(nevery, nrepeat, nfreq, step))
    }

    /// A schedule defined at `step` (its first sample at `nextvalid`).
    pub fn new(nevery: i64, nrepeat: i64, nfreq: i64, step: i64) -> Every {
        let mut e = Every {
            nevery,
            nrepeat,
            nfreq,
            start: 0,
            nvalid: 0,
            nvalid_last: -1,
            irepeat: 0,
        };
        e.nvalid = e.nextvalid(step);
        e
    }

    /// LAMMPS `FixAveTime::nextvalid`.
    pub(crate) fn nextvalid(&self, step: i64) -> i64 {
        // (saturating: a step count near the i64 limit never wraps around)
        let mut nvalid = (step / self.nfreq)
            .saturating_mul(self.nfreq)
            .saturating_add(self.nfreq);
        if nvalid < self.start {
            let k = (self.start - nvalid).saturating_add(self.nfreq - 1) / self.nfreq;
            nvalid = nvalid.saturating_add(k.saturating_mul(self.nfreq));
        }
        if nvalid - self.nfreq == step && self.nrepeat == 1 {
            nvalid = step;
        } else {
            nvalid -= (self.nrepeat - 1) * self.nevery;
        }
        if nvalid < step {
            nvalid = nvalid.saturating_add(self.nfreq);
        }
        nvalid
    }

    /// Run setup (LAMMPS `init`): a schedule left behind (a step moved past it) starts again.
    pub fn init(&mut self, step: i64) {
        if self.nvalid < step {
            self.irepeat = 0;
            self.nvalid = self.nextvalid(step);
        }
    }

    /// Whether this step takes a sample, and where it falls in its window.
    pub(crate) fn due(&mut self, step: i64, style: &str) -> Result<Option<Sample>> {
        if step < self.nvalid_last || step > self.nvalid {
            return Err(Diag::new(format!(
                "invalid timestep reset for fix {style} (step {step}, next sample at {})",
                self.nvalid
            )));
        }
        if step != self.nvalid {
            return Ok(None);
        }
        self.nvalid_last = self.nvalid;
        let first = self.irepeat == 0;
        self.irepeat += 1;
        if self.irepeat < self.nrepeat {
            self.nvalid = self.nvalid.saturating_add(self.nevery);
            return Ok(Some(Sample { first, last: false }));
        }
        self.irepeat = 0;
        self.nvalid = step.saturating_add(self.nfreq) - (self.nrepeat - 1) * self.nevery;
        Ok(Some(Sample { first, last: true }))
    }
}

/// `ave one|running|window M` of the averaging fixes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Ave {
    #[default]
    One,
    Running,
    Window(usize),
}

/// Parse `ave one|running|window M` at `a[k]` (the word after `ave`); returns it and the words used.
pub(crate) fn parse_ave(a: &Args, k: usize) -> Result<(Ave, usize)> {
    Ok(match a.choice(k, "ave", &["one", "running", "window"])? {
        "one" => (Ave::One, 1),
        "running" => (Ave::Running, 1),
        _ => (
            Ave::Window(a.int_min(k + 1, 1, "the window length M")? as usize),
            2,
        ),
    })
}

/// The output keywords `fix ave/time` and `fix ave/chunk` share: `ave one|running|window M`,
/// `file F` or `append F` (the file is added to, header included, as LAMMPS does), `overwrite`
/// (with `ave running`: the file holds its header and the latest output only), `format F` (one
/// value's C format, " %g" by default, used as written), `title1..3`.
#[derive(Clone, Debug, PartialEq)]
pub struct Output {
    pub ave: Ave,
    pub file: Option<String>,
    pub append: bool,
    pub overwrite: bool,
    pub format: String,
    pub titles: [Option<String>; 3],
    /// the file's length once its header is written: where `overwrite` writes each output
    pub filepos: Option<u64>,
}

impl Default for Output {
    fn default() -> Self {
        Output {
            ave: Ave::One,
            file: None,
            append: false,
            overwrite: false,
            format: " %g".into(),
            titles: [None, None, None],
            filepos: None,
        }
    }
}

impl Output {
    /// Read the keyword at `a[k]` if it is one of these; gives the number of words it took.
    pub fn keyword(&mut self, a: &Args, k: usize) -> Result<Option<usize>> {
        Ok(Some(match a.word(k, "a keyword")? {
            "ave" => {
                let (ave, n) = parse_ave(a, k + 1)?;
                self.ave = ave;
                1 + n
            }
            w @ ("file" | "append") => {
                self.file = Some(a.word(k + 1, "a file name")?.to_string());
                self.append = w == "append";
                2
            }
            "overwrite" => {
                self.overwrite = true;
                1
            }
            "format" => {
                let f = a.word(k + 1, "a C format for one value, such as ' %.6g'")?;
                crate::printf::c_format(f, 1.0).map_err(|e| Diag::new(e.message).word(f))?;
                self.format = f.to_string();
                2
            }
            w @ ("title1" | "title2" | "title3") => {
                let i = (w.as_bytes()[5] - b'1') as usize;
                self.titles[i] = Some(a.word(k + 1, "a title line")?.to_string());
                2
            }
            _ => return Ok(None),
        }))
    }

    /// Header line `i` (0..3): the title given, or LAMMPS's default.
    pub fn title(&self, i: usize, default: String) -> String {
        self.titles[i].clone().unwrap_or(default)
    }

    /// LAMMPS: "Fix ave/time overwrite keyword requires ave running setting" (and ave/chunk).
    pub fn check(&self, fix: &str) -> Result<()> {
        if self.overwrite && self.ave != Ave::Running {
            return Err(Diag::new(format!(
                "overwrite needs ave running (LAMMPS: Fix {fix} overwrite keyword requires ave running setting)"
            ))
            .word("overwrite"));
        }
        Ok(())
    }

    /// Start the file: truncated (or, with `append`, kept) and the header written.
    pub fn open(&mut self, sim: &mut dyn Pointers, header: &str, what: &str) -> Result<()> {
        let Some(f) = self.file.clone() else {
            return Ok(());
        };
        if self.append {
            crate::pointers::ensure_parent_dir(sim, &f, what)?;
            crate::files::lock_for_run(sim.check_mode(), &f)?;
            super::append_output(&f, header)?;
        } else {
            super::create_output_file(sim, &f, header, what)?;
        }
        self.filepos = std::fs::metadata(&f).ok().map(|m| m.len());
        Ok(())
    }

    /// Write one output: appended, or with `overwrite` in place of the previous one.
    pub fn write(&self, text: &str) -> Result<()> {
        let Some(f) = &self.file else {
            return Ok(());
        };
        match (self.overwrite, self.filepos) {
            (true, Some(pos)) => {
                use std::io::{Seek, SeekFrom, Write};
                std::fs::OpenOptions::new()
                    .write(true)
                    .open(f)
                    .and_then(|mut h| {
                        h.set_len(pos)?;
                        h.seek(SeekFrom::Start(pos))?;
                        h.write_all(text.as_bytes())
                    })
                    .map_err(|e| {
                        Diag::new(format!("cannot write the output file: {e}")).word(f.clone())
                    })
            }
            _ => super::append_output(f, text),
        }
    }
}

/// The averages over Nfreq outputs that `ave running` and `ave window M` write.
#[derive(Clone, Debug, PartialEq, Default)]
pub(crate) struct Across {
    /// the last outputs (window) or their sum (running: one entry)
    pub kept: std::collections::VecDeque<Vec<f64>>,
    /// window: the running total of the outputs in the window
    pub total: Vec<f64>,
    pub norm: usize,
}

impl Across {
    /// Add one output's values; gives the averages written and the sums they come from
    /// (`fix ave/chunk` writes the sum of the counts as its Total-count, as LAMMPS's).
    pub fn add(&mut self, ave: Ave, one: Vec<f64>) -> (Vec<f64>, Vec<f64>) {
        match ave {
            Ave::One => (one.clone(), one),
            Ave::Running => {
                if self.kept.front().is_none_or(|v| v.len() != one.len()) {
                    self.kept.clear();
                    self.kept.push_back(vec![0.0; one.len()]);
                    self.norm = 0;
                }
                let total = self.kept.front_mut().unwrap();
                for (t, v) in total.iter_mut().zip(&one) {
                    *t += v;
                }
                self.norm += 1;
                let avg = total.iter().map(|t| t / self.norm as f64).collect();
                (avg, total.clone())
            }
            Ave::Window(m) => {
                // LAMMPS keeps a running total: the new output added, then the one leaving the
                // window subtracted (FixAveTime/FixAveChunk::end_of_step), in that order
                if self.total.len() != one.len() {
                    self.kept.clear();
                    self.total = vec![0.0; one.len()];
                }
                let full = self.kept.len() == m;
                for (j, t) in self.total.iter_mut().enumerate() {
                    *t += one[j];
                    if full {
                        *t -= self.kept[0][j];
                    }
                }
                if full {
                    self.kept.pop_front();
                }
                self.kept.push_back(one);
                let n = self.kept.len();
                let avg = self.total.iter().map(|t| t / n as f64).collect();
                (avg, self.total.clone())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn every(nevery: i64, nrepeat: i64, nfreq: i64, step: i64) -> Every {
        Every::new(nevery, nrepeat, nfreq, step)
    }

    fn samples(mut e: Every, upto: i64) -> Vec<(i64, bool)> {
        (0..=upto)
            .filter_map(|t| e.due(t, "ave/time").unwrap().map(|s| (t, s.last)))
            .collect()
    }

    // The example of LAMMPS's fix ave/time page: 10 5 100 samples at 60, 70, 80, 90, 100.
    #[test]
    fn samples_end_on_multiples_of_nfreq() {
        let s = samples(every(10, 5, 100, 0), 200);
        let steps: Vec<i64> = s.iter().map(|x| x.0).collect();
        assert_eq!(steps, [60, 70, 80, 90, 100, 160, 170, 180, 190, 200]);
        assert!(s[4].1 && !s[3].1 && s[9].1);
    }

    // Nrepeat 1: the step of definition itself when it is a multiple of Nfreq.
    #[test]
    fn nrepeat_one_includes_the_current_step() {
        let s = samples(every(5, 1, 5, 0), 12);
        assert_eq!(s, [(0, true), (5, true), (10, true)]);
        assert_eq!(every(5, 1, 5, 3).nvalid, 5);
    }

    #[test]
    fn running_and_window_averages() {
        let mut a = Across::default();
        assert_eq!(a.add(Ave::Running, vec![1.0]).0, vec![1.0]);
        assert_eq!(a.add(Ave::Running, vec![3.0]), (vec![2.0], vec![4.0]));
        let mut w = Across::default();
        w.add(Ave::Window(2), vec![1.0]);
        w.add(Ave::Window(2), vec![3.0]);
        assert_eq!(w.add(Ave::Window(2), vec![7.0]).0, vec![5.0]);
    }
}
