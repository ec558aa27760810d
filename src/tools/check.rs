//! `sable check`.

/// Entry point: the arguments after `sable check`; returns the exit status.
pub fn main(args: &[String]) -> i32 {
    eprintln!("sable check: not available in this build ({} arguments)", args.len());
    2
}
