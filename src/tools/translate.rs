//! `sable translate`.

/// Entry point: the arguments after `sable translate`; returns the exit status.
pub fn main(args: &[String]) -> i32 {
    eprintln!("sable translate: not available in this build ({} arguments)", args.len());
    2
}
