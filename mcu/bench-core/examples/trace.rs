//! Debugging aid: prints the checksums of one image as the host computes them.
//! usage: trace <image name>   (build with --features trace to get one per step)
use bench_core::{Harness, Label, IMAGES};
struct P;
impl Harness for P {
    fn start(&mut self, _: &Label) {}
    fn end(&mut self, _: &Label) {}
    fn checksum(&mut self, l: &Label, sum: u32) {
        println!(
            "checksum {sum:#010x} {} {} {}",
            l.precision, l.mode, l.iters
        );
    }
}
fn main() {
    let name = std::env::args().nth(1).unwrap_or_default();
    match IMAGES.iter().find(|(n, _)| *n == name) {
        Some(&(_, img)) => bench_core::run(img, &mut P),
        None => eprintln!("unknown image {name}"),
    }
}
