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
    /// Exit with status 1 when the relative MSE is larger (or not a number), or a pixel is
    /// NaN or infinite.
    #[arg(long, value_parser = threshold)]
    max_relmse: Option<f64>,
    /// Exit with status 1 when a channel mean deviates more, relatively (0.01 = 1%), or a
    /// pixel is NaN or infinite.
    #[arg(long, value_parser = threshold)]
    max_mean_deviation: Option<f64>,
    /// Tile size in pixels for the worst-tile measure.
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..))]
    tile: u32,
}

/// A threshold: a finite number of at least 0 (a NaN one could never be exceeded).
fn threshold(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() && x >= 0.0 => Ok(x),
        Ok(x) => Err(format!(
            "a threshold must be a finite number of at least 0, not {x}"
        )),
        Err(e) => Err(format!("`{text}` is not a number: {e}")),
    }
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
    // a NaN or infinite pixel makes the measures NaN or skews them: with a threshold given it
    // fails the comparison, whatever they say
    let non_finite =
        |img: &snell::film::Image| img.pixels.iter().filter(|p| !p.is_finite()).count();
    let (bad, bad_reference) = (non_finite(&a), non_finite(&r));
    if bad + bad_reference > 0 {
        out!("non-finite pixels   {bad} in the image, {bad_reference} in the reference");
        if args.max_relmse.is_some() || args.max_mean_deviation.is_some() {
            out!("FAIL: NaN or infinite pixels");
            pass = false;
        }
    }
    if let Some(max) = args.max_relmse {
        // a NaN measure fails too
        if c.relative_mse.is_nan() || c.relative_mse > max {
            out!("FAIL: relative MSE {:.6e} > {max:e}", c.relative_mse);
            pass = false;
        }
    }
    if let Some(max) = args.max_mean_deviation {
        if c.mean_deviation.is_nan() || c.mean_deviation > max {
            out!("FAIL: mean deviation {:.6} > {max}", c.mean_deviation);
            pass = false;
        }
    }
    Ok(pass)
}
