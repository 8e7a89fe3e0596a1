//! `inclino-study`: see `inclino_study::cli` and `--help`.

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Err(e) = inclino_study::cli::main(&args) {
        eprintln!("error: {e}");
        std::process::exit(2);
    }
}
