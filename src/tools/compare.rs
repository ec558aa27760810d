//! `sable compare`.

/// Entry point: the arguments after `sable compare`; returns the exit status.
pub fn main(args: &[String]) -> i32 {
    eprintln!("sable compare: not available in this build ({} arguments)", args.len());
    2
}
