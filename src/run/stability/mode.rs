//! `-stability stop|warn|off`: what the run does when a check of [`super`] fires.

/// `-stability stop|warn|off`: stop the run, warn and go on, or check nothing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Mode {
    #[default]
    Stop,
    Warn,
    Off,
}

impl Mode {
    /// The mode of a command-line word.
    pub fn parse(w: &str) -> Option<Mode> {
        match w {
            "stop" => Some(Mode::Stop),
            "warn" => Some(Mode::Warn),
            "off" => Some(Mode::Off),
            _ => None,
        }
    }
}
