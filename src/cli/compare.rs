//! `snell compare A.exr REF.exr`.

use clap::Args;
use snell::film::{compare, error_image, read_exr, write_image};
use std::path::PathBuf;

#[derive(Args)]
pub struct CompareArgs {
    /// The image to check (EXR).
    image: PathBuf,
    /// The reference (EXR), same size.
    reference: PathBuf,
    /// Write a false-colour picture of the per-pixel error (PNG).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Exit with status 1 when the relative MSE is larger.
    #[arg(long)]
    max_relmse: Option<f64>,
    /// Exit with status 1 when a channel mean deviates more, relatively (0.01 = 1%).
    #[arg(long)]
    max_mean_deviation: Option<f64>,
    /// Tile size in pixels for the worst-tile measure.
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..))]
    tile: u32,
}

/// Prints the measures; `Ok(false)` when a threshold is exceeded.
pub fn run(args: CompareArgs) -> Result<bool, String> {
    let a = read_exr(&args.image)?;
    let r = read_exr(&args.reference)?;
    if (a.width, a.height) != (r.width, r.height) {
        return Err(format!(
            "{} is {}x{} but {} is {}x{}",
            args.image.display(),
            a.width,
            a.height,
            args.reference.display(),
            r.width,
            r.height
        ));
    }
    let c = compare(&a, &r, args.tile);
    let ratio = c.mean / c.reference_mean;
    out!("relative MSE        {:.6e}", c.relative_mse);
    out!(
        "mean                {:.6} {:.6} {:.6}",
        c.mean.x,
        c.mean.y,
        c.mean.z
    );
    out!(
        "reference mean      {:.6} {:.6} {:.6}",
        c.reference_mean.x,
        c.reference_mean.y,
        c.reference_mean.z
    );
    out!(
        "mean ratio          {:.5} {:.5} {:.5}",
        ratio.x,
        ratio.y,
        ratio.z
    );
    out!("mean deviation      {:.4}%", 100.0 * c.mean_deviation);
    out!(
        "worst {}x{} tile    ({}, {}): {:.4}% off",
        args.tile,
        args.tile,
        c.worst_tile.0,
        c.worst_tile.1,
        100.0 * c.worst_tile.2
    );
    if let Some(out) = &args.out {
        write_image(&error_image(&a, &r), out).map_err(|e| e.to_string())?;
    }
    let mut pass = true;
    if let Some(max) = args.max_relmse {
        if c.relative_mse > max {
            out!("FAIL: relative MSE {:.6e} > {max:e}", c.relative_mse);
            pass = false;
        }
    }
    if let Some(max) = args.max_mean_deviation {
        if c.mean_deviation > max {
            out!("FAIL: mean deviation {:.6} > {max}", c.mean_deviation);
            pass = false;
        }
    }
    Ok(pass)
}
