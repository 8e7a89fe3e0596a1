//! `inclino-study`: see `inclino_study::cli` and `--help`.

use clap::Parser;

fn main() {
    let argv: Vec<String> = std::env::args().collect();
    let args = inclino_study::cli::Args::parse();
    if let Err(e) = inclino_study::cli::run(args, &argv) {
        eprintln!("error: {e:#}");
        std::process::exit(2);
    }
}
