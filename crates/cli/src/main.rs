//! `shutter`: render camera motion blur from a scene file.
//!
//! Exit codes: 0 success, 2 bad input (scene, mesh, arguments, or a path the chosen
//! scheme cannot take), 1 anything else. One message on stderr, never a panic.

mod args;
mod commands;
mod device;
mod error;
mod font;
mod frames;
mod grid;
mod shot;

use std::process::ExitCode;

use clap::error::ErrorKind;
use clap::Parser;

use error::BadInput;

/// Mesa's Vulkan device-selection layer (`VK_LAYER_MESA_device_select`, installed with
/// lavapipe) connects to a Wayland display to rank GPUs, and libwayland prints
/// `error: XDG_RUNTIME_DIR is invalid or not set` when there is no session: a line a user
/// reads as a failure of a render that succeeded. Without a session there is no display
/// GPU to prefer, so the layer is switched off by its own variable, `NODEVICE_SELECT`;
/// wgpu picks the adapter itself either way.
fn quiet_device_select() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none()
        && std::env::var_os("NODEVICE_SELECT").is_none()
    {
        // Called first thing in main, before any thread exists.
        std::env::set_var("NODEVICE_SELECT", "1");
    }
}

fn main() -> ExitCode {
    quiet_device_select();
    let cli = match args::Cli::try_parse() {
        Ok(c) => c,
        Err(e) if e.kind() == ErrorKind::ValueValidation => {
            // A value our parsers refused: the one line that names the flag and why.
            let text = e.render().to_string();
            eprintln!("{}", text.lines().next().unwrap_or_default());
            return ExitCode::from(2);
        }
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if let Some(b) = e.downcast_ref::<BadInput>() {
                eprintln!("error: {b}");
                ExitCode::from(2)
            } else {
                eprintln!("error: {e:#}");
                ExitCode::from(1)
            }
        }
    }
}
