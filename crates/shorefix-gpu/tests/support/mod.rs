//! The one GPU adapter of a test binary, shared by its tests.

use std::sync::OnceLock;

use shorefix_gpu::{GpuError, GpuGenerator};

/// The generator on the adapter wgpu finds, made once per test binary; `None`
/// when there is none, after a line saying the GPU tests are skipped. Under
/// `CI=true` a missing adapter fails instead: the test command installs
/// Mesa's lavapipe, which is an adapter, so none there means the GPU tests
/// would silently test nothing. An adapter that exists but fails panics.
pub fn gpu() -> Option<&'static GpuGenerator> {
    static GPU: OnceLock<Option<GpuGenerator>> = OnceLock::new();
    GPU.get_or_init(|| match GpuGenerator::new() {
        Ok(g) => {
            eprintln!("GPU adapter: {}", g.describe());
            Some(g)
        }
        Err(GpuError::NoAdapter(why)) => {
            assert!(
                std::env::var("CI").as_deref() != Ok("true"),
                "no GPU adapter under CI=true ({why}): install Mesa's lavapipe (mesa-vulkan-drivers, libvulkan1)"
            );
            eprintln!("no GPU adapter ({why}): GPU tests skipped");
            None
        }
        Err(e) => panic!("GPU adapter present but unusable: {e}"),
    })
    .as_ref()
}
