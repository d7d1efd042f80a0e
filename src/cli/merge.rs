//! `snell merge PART... -o OUT`: the image of a render from its parts (the shards and crops
//! of a render farm), bit-identical to the render on one machine (docs/render-farm.md).

use clap::Args;
use snell::film::part::merge_files;
use snell::film::{ImageFormat, OutputFile, CHANNELS_NEED_EXR};
use std::path::PathBuf;

#[derive(Args)]
pub struct MergeArgs {
    /// The part files (`snell render --shard K/N` or `--crop`, or a checkpoint): together,
    /// every sample of every pixel once.
    #[arg(required = true)]
    parts: Vec<PathBuf>,
    /// The image to write: .png or .exr, as `snell render` writes it.
    #[arg(short, long)]
    output: PathBuf,
    /// Also write each pixel's variance (of its estimate) to this EXR.
    #[arg(long, value_name = "FILE.exr")]
    variance: Option<PathBuf>,
    /// No summary.
    #[arg(short, long)]
    quiet: bool,
}

pub fn run(args: MergeArgs) -> Result<(), String> {
    let mut output = OutputFile::create(&args.output).map_err(|e| e.to_string())?;
    let variance_output = match &args.variance {
        Some(v) if ImageFormat::from_path(v) != Some(ImageFormat::Exr) => {
            return Err(format!(
                "{}: the variance is written as OpenEXR: use an .exr name",
                v.display()
            ))
        }
        Some(v) => Some(OutputFile::create(v).map_err(|e| e.to_string())?),
        None => None,
    };
    // one part in memory at a time, beside the running sums
    let merged = merge_files(&args.parts)?;
    let job = &merged.job;
    if merged.channels.named && output.format() == ImageFormat::Png {
        return Err(format!("{}: {CHANNELS_NEED_EXR}", args.output.display()));
    }
    let [_, _, w, h] = job.window;
    let developed: Vec<_> = merged
        .layers
        .iter()
        .map(|l| l.develop(job.window, job.spp, job.spp))
        .collect();
    // the header `snell render` gives the whole render
    output.set_attribute(
        "snell.render",
        &format!("spp={} samples=0..{}", job.spp, job.spp),
    );
    if merged.channels.named {
        let images: Vec<_> = developed.iter().map(|(i, _)| i.clone()).collect();
        output
            .commit_channels(&merged.channels.assemble(&images, w, h))
            .map_err(|e| e.to_string())?;
    } else {
        output.commit(&developed[0].0).map_err(|e| e.to_string())?;
    }
    if let Some(v) = variance_output {
        v.commit(&developed[0].1).map_err(|e| e.to_string())?;
    }
    if !args.quiet {
        eprintln!(
            "{}: {}x{} at {} spp, merged from {} parts",
            args.output.display(),
            w,
            h,
            job.spp,
            args.parts.len()
        );
    }
    Ok(())
}
