//! Debugging aid: prints the checksums of one image as the host computes them.
//! usage: trace <image name>   (build with --features trace to get one per step)
use bench_core::{Harness, Image, Label};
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
    let mut found = None;
    Image::each(|i| {
        if i.to_string() == name {
            found = Some(i);
        }
    });
    match found {
        Some(img) => bench_core::run(img, &mut P),
        None => eprintln!("unknown image {name}"),
    }
}
