//! One render's inputs, checked once: the scene, the frame's camera, the image settings
//! and the kernel mode.

use shutter_core::scene::ImageSettings;

use crate::camera::FrameCamera;
use crate::error::RenderError;
use crate::image::check_settings;
use crate::layout::RenderMode;
use crate::scene::Scene;

/// What one render draws: the GPU path and the CPU reference take the same job.
#[derive(Clone, Copy, Debug)]
pub struct RenderJob<'a> {
    scene: &'a Scene,
    camera: &'a FrameCamera,
    settings: ImageSettings,
    mode: RenderMode,
}

impl<'a> RenderJob<'a> {
    /// A job with direct lighting ([`RenderMode::Shade`]).
    ///
    /// # Errors
    /// `RenderError::Settings` for an empty image or zero spp; `RenderError::FrameSize`
    /// when `camera` was made for another frame size than `settings` asks.
    pub fn new(
        scene: &'a Scene,
        camera: &'a FrameCamera,
        settings: &ImageSettings,
    ) -> Result<RenderJob<'a>, RenderError> {
        check_settings(settings)?;
        let image = (settings.width, settings.height);
        if camera.size() != image {
            return Err(RenderError::FrameSize {
                camera: camera.size(),
                image,
            });
        }
        Ok(RenderJob {
            scene,
            camera,
            settings: *settings,
            mode: RenderMode::Shade,
        })
    }

    /// The same job in another kernel mode (e.g. primary rays only, for throughput).
    #[must_use]
    pub fn with_mode(self, mode: RenderMode) -> RenderJob<'a> {
        RenderJob { mode, ..self }
    }

    /// The scene.
    pub fn scene(&self) -> &'a Scene {
        self.scene
    }

    /// The camera.
    pub fn camera(&self) -> &'a FrameCamera {
        self.camera
    }

    /// The image settings.
    pub fn settings(&self) -> &ImageSettings {
        &self.settings
    }

    /// The kernel mode.
    pub fn mode(&self) -> RenderMode {
        self.mode
    }

    /// Pixel samples in the whole image: width · height · spp.
    pub fn total_samples(&self) -> u64 {
        u64::from(self.settings.width)
            * u64::from(self.settings.height)
            * u64::from(self.settings.spp)
    }
}
