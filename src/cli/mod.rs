//! The command line: `snell render`, `snell merge`, `snell compare`, `snell bench`.

/// `println!` for the commands' results, which stops quietly where standard output has been
/// closed (`snell bench rays ... | head -1`) instead of panicking as `println!` does, and
/// returns any other write error from the enclosing function (which returns
/// `Result<_, String>`).
macro_rules! out {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if let Err(e) = writeln!(std::io::stdout().lock(), $($arg)*) {
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                std::process::exit(0);
            }
            return Err(format!("cannot write to standard output: {e}"));
        }
    }};
}

mod bench;
mod bench_render;
mod compare;
mod interrupt;
mod merge;
mod render;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Snell: a ray tracer that follows the lecture.
#[derive(Parser)]
#[command(name = "snell", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Render a scene to a PNG (8-bit sRGB) or EXR (linear float) image.
    // `--threads -1` reaches the number's parser ("invalid digit"), not "unexpected argument"
    #[command(allow_negative_numbers = true)]
    Render(Box<render::RenderArgs>),
    /// Merge the parts of a render (its shards and crops) into its image, bit-identical to
    /// rendering it on one machine.
    Merge(merge::MergeArgs),
    /// Compare an EXR image with a reference EXR: relative MSE, channel means, worst tile.
    Compare(compare::CompareArgs),
    /// Benchmarks (`snell bench rays`: the acceleration structure on ray files).
    Bench(bench::BenchArgs),
}

/// Exit status for bad input: a scene that does not load, an output that cannot be written.
pub const EXIT_BAD_INPUT: u8 = 2;

pub fn run() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Render(args) => match render::run(*args) {
            Ok(0) => Ok(()),
            // stopped by a signal: its image was written; the shell's status for the signal
            Ok(status) => return ExitCode::from(status),
            Err(e) => Err(e),
        },
        Command::Merge(args) => merge::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Compare(args) => match compare::run(args) {
            // the images differ by more than the thresholds given
            Ok(false) => return ExitCode::from(1),
            Ok(true) => Ok(()),
            Err(e) => Err(e),
        },
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(EXIT_BAD_INPUT)
        }
    }
}
