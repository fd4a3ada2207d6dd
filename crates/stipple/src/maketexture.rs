//! `stipple maketexture IN OUT`: the MakeTexture request from the command line, through
//! the same `texture::make_texture` the renderer uses.

use std::process::ExitCode;

use crate::cli::MakeTextureArgs;

pub fn run(args: &MakeTextureArgs) -> ExitCode {
    match make(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("stipple: maketexture: {e}");
            ExitCode::FAILURE
        }
    }
}

fn make(args: &MakeTextureArgs) -> Result<(), texture::TextureError> {
    texture::make_texture(
        &args.input,
        &args.output,
        texture::parse_wrap(&args.swrap)?,
        texture::parse_wrap(&args.twrap)?,
        texture::parse_filter(&args.filter)?,
        args.swidth,
        args.twidth,
    )
}
