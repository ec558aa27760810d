//! `fix ID group print N "text" [file F | append F] [screen yes|no] [title T]` (doc
//! `fix_print.rst`, LAMMPS `FixPrint`): the text, with its `$name` and `$(formula)` substituted
//! at that step, every N steps; also at a run's setup when the step is a multiple of N. Quote
//! the text so that the reader leaves its `$` for the fix. The file starts with the line
//! `# Fix print output for fix ID` (or the title).

use crate::error::{Diag, Result};
use crate::fix::{mask, FixArgs, FixEntry, FixInfo, FixStyle, Reads, ReadsWhen};
use crate::input::args::Args;
use crate::pointers::Pointers;
use crate::style::{Status, StyleInfo};

pub(crate) const ENTRY: FixEntry = FixEntry {
    info: StyleInfo {
        name: "print",
        status: Status::Partial,
        summary: "print a text with its variables and formulas substituted every N steps, to screen and file",
        usage: "fix ID group print N \"text\" [file F | append F] [screen yes|no] [title T]",
        notes: "`file`, `append`, `screen`, `title`; prints at a run's setup too, as LAMMPS; \
        the next step from a variable (`v_name` for N) not yet",
    },
    create,
};

fn create(sim: &mut dyn Pointers, f: &FixArgs) -> Result<Box<dyn FixStyle>> {
    Ok(Box::new(Print::parse(sim, f.args, f.id)?))
}

#[derive(Clone, Debug, PartialEq, Default)]
pub(crate) struct Print {
    pub nevery: i64,
    pub text: String,
    pub file: Option<String>,
    pub screen: bool,
    pub next_print: i64,
}

impl Print {
    pub fn parse(sim: &mut dyn Pointers, a: &Args, id: &str) -> Result<Print> {
        if a.get(0).is_some_and(|w| w.starts_with("v_")) {
            return Err(Diag::new(
                "sable does not support fix print with a variable for the next step yet (give N)",
            )
            .word(a.w[0].text.clone()));
        }
        let nevery = a.int_min(0, 1, "N, the steps between prints")?;
        let text = a.word(1, "the text to print (quote it)")?.to_string();
        let mut p = Print {
            nevery,
            text,
            file: None,
            screen: true,
            next_print: 0,
        };
        let mut title = None;
        let mut append = false;
        let mut k = 2;
        while k < a.len() {
            match a.word(k, "a keyword")? {
                w @ ("file" | "append") => {
                    p.file = Some(a.word(k + 1, "a file name")?.to_string());
                    append = w == "append";
                    k += 2;
                }
                "screen" => {
                    p.screen = a.yes_no(k + 1, "screen")?;
                    k += 2;
                }
                "title" => {
                    title = Some(a.word(k + 1, "a title line")?.to_string());
                    k += 2;
                }
                _ => return Err(a.unknown_keyword(k, &["file", "append", "screen", "title"])),
            }
        }
        if let Some(f) = &p.file {
            let head = format!(
                "{}\n",
                title.unwrap_or_else(|| format!("# Fix print output for fix {id}"))
            );
            if append {
                crate::files::lock_for_run(sim.check_mode(), f)?;
                super::append_output(f, &head)?;
            } else {
                super::create_output_file(sim, f, &head, "fix print")?;
            }
        }
        Ok(p)
    }

    /// Run setup (`FixPrint::init`): the next print is this step if it is a multiple of N.
    fn init_schedule(&mut self, step: i64) {
        self.next_print = if step % self.nevery == 0 {
            step
        } else {
            (step / self.nevery)
                .saturating_mul(self.nevery)
                .saturating_add(self.nevery)
        };
    }

    /// `FixPrint::end_of_step` (also called at run setup).
    fn write(&mut self, sim: &mut dyn Pointers) -> Result<()> {
        if sim.sys().step != self.next_print {
            return Ok(());
        }
        let text = sim.substitute(&self.text)?;
        if self.screen {
            sim.line(&text);
        }
        if let Some(f) = &self.file {
            super::append_output(f, &format!("{text}\n"))?;
        }
        self.next_print = (sim.sys().step / self.nevery)
            .saturating_mul(self.nevery)
            .saturating_add(self.nevery);
        Ok(())
    }
}

impl FixStyle for Print {
    fn setmask(&self) -> u32 {
        mask::END_OF_STEP
    }
    fn setup_run(&mut self, sim: &mut dyn Pointers, _f: &FixInfo) -> Result<()> {
        self.init_schedule(sim.sys().step);
        Ok(())
    }
    fn end_of_step(&mut self, sim: &mut dyn Pointers, _f: &FixInfo) -> Result<()> {
        self.write(sim)
    }
    fn acts_on(&self, step: i64) -> bool {
        self.next_print == step
    }
    fn reads(&self) -> Option<(ReadsWhen, Vec<Reads<'_>>)> {
        Some((ReadsWhen::ItsSteps, vec![Reads::Text(&self.text)]))
    }
}
