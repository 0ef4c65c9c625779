//! The changed rectangles of a texture read back into a CPU image that keeps the last frames.
//!
//! [`DamageReadback::record`] adds to a frame's commands copies of the rectangles that changed
//! (the compositor's damage) from a texture into a staging buffer laid out like it (rows padded to
//! wgpu's 256 bytes). The buffer mirrors the whole texture: all of it is copied when the buffer is
//! made (the first frame, a new size), its damage every frame after. [`DamageReadback::read`], once
//! the commands ran, maps the buffer and writes into an image what it lacks, by the image's age
//! (how many frames old its contents are, as a swapchain's buffer age: 1 holds the last frame,
//! 2 the one before, 0 unknown): this frame's rectangles at age 1, the last two frames' at age 2,
//! everything otherwise. It returns the rectangles written, which are what a presenter shows. Four
//! bytes a pixel, copied as they are (the window's canvas is BGRA8).

use super::gpu::{map_for_reading, padded_row};
use super::pixel_rects::{add, intersect};
use super::RenderError;

/// The staging buffer and the rectangles of the last two frames.
#[derive(Default)]
pub struct DamageReadback {
    /// The staging buffer, the texture size it mirrors and its row pitch (bytes).
    staging: Option<(wgpu::Buffer, [u32; 2], u32)>,
    /// The staging buffer was made this frame: the whole texture is copied into it.
    fresh: bool,
    /// This frame's and the last frame's rectangles (x, y, width, height).
    rects: Vec<[u32; 4]>,
    last_rects: Vec<[u32; 4]>,
}

/// What to write into an image of `age` for it to show this frame: `rects` (this frame's damage),
/// with `last` (the last frame's) at age 2, else all of `whole`; each cut to `whole` (the image).
fn to_write(age: u8, rects: &[[u32; 4]], last: &[[u32; 4]], whole: [u32; 4]) -> Vec<[u32; 4]> {
    let mut out = Vec::new();
    match age {
        1 | 2 => {
            let older = if age == 2 { last } else { &[] };
            for &r in rects.iter().chain(older) {
                if let Some(r) = intersect(r, whole) {
                    add(&mut out, r);
                }
            }
        }
        _ => out.push(whole),
    }
    out
}

/// Copies the pixels (4 bytes each) of `rect` (x, y, width, height) from `src`, rows `src_pitch`
/// bytes apart, into the same place of `dst`, rows `dst_pitch` bytes apart.
fn copy_rect(src: &[u8], src_pitch: usize, dst: &mut [u8], dst_pitch: usize, rect: [u32; 4]) {
    let [x, y, w, h] = rect.map(|v| v as usize);
    for row in y..y + h {
        let from = row * src_pitch + 4 * x;
        let to = row * dst_pitch + 4 * x;
        dst[to..to + 4 * w].copy_from_slice(&src[from..from + 4 * w]);
    }
}

impl DamageReadback {
    /// Records into `encoder` copies of `damage` (pixel rectangles) of `texture` (four bytes a
    /// pixel, with `COPY_SRC`) into the staging buffer: all of the texture when the buffer is new.
    pub fn record(
        &mut self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        texture: &wgpu::Texture,
        damage: &[[u32; 4]],
    ) {
        let size = [texture.width(), texture.height()];
        if self.staging.as_ref().is_none_or(|(_, s, _)| *s != size) {
            let p = padded_row(size[0]);
            let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("cdpr readback"),
                size: u64::from(p) * u64::from(size[1]),
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            });
            self.staging = Some((buffer, size, p));
            self.fresh = true;
        }
        let Some((buffer, _, p)) = &self.staging else {
            return;
        };
        std::mem::swap(&mut self.rects, &mut self.last_rects);
        self.rects.clear();
        if self.fresh {
            self.rects.push([0, 0, size[0], size[1]]);
        } else {
            self.rects.extend_from_slice(damage);
        }
        for &[x, y, w, h] in &self.rects {
            encoder.copy_texture_to_buffer(
                wgpu::TexelCopyTextureInfo {
                    texture,
                    mip_level: 0,
                    origin: wgpu::Origin3d { x, y, z: 0 },
                    aspect: wgpu::TextureAspect::All,
                },
                wgpu::TexelCopyBufferInfo {
                    buffer,
                    layout: wgpu::TexelCopyBufferLayout {
                        offset: u64::from(y) * u64::from(*p) + 4 * u64::from(x),
                        bytes_per_row: Some(*p),
                        rows_per_image: None,
                    },
                },
                wgpu::Extent3d {
                    width: w,
                    height: h,
                    depth_or_array_layers: 1,
                },
            );
        }
    }

    /// After the commands of [`DamageReadback::record`] were submitted: waits for them and
    /// writes into `image` (`size` pixels, four bytes each, rows packed), whose contents are `age`
    /// frames old, what it lacks. Returns the rectangles written.
    pub fn read(
        &mut self,
        device: &wgpu::Device,
        age: u8,
        image: &mut [u8],
        size: [u32; 2],
    ) -> Result<Vec<[u32; 4]>, RenderError> {
        let Some((staging, mirrored, p)) = &self.staging else {
            return Ok(Vec::new());
        };
        let whole = [0, 0, size[0].min(mirrored[0]), size[1].min(mirrored[1])];
        let regions = to_write(age, &self.rects, &self.last_rects, whole);
        let slice = staging.slice(..);
        map_for_reading(device, &slice)?;
        let copied = slice.get_mapped_range().map(|src| {
            for &r in &regions {
                copy_rect(&src, *p as usize, image, 4 * size[0] as usize, r);
            }
        });
        staging.unmap();
        self.fresh = false;
        copied.map_err(|e| RenderError::Readback(e.to_string()))?;
        Ok(regions)
    }
}

#[cfg(test)]
mod tests {
    use super::{copy_rect, padded_row, to_write};

    #[test]
    fn rows_are_padded_to_the_copy_alignment() {
        assert_eq!(padded_row(1280), 5120);
        assert_eq!(padded_row(900), 3840);
        assert_eq!(padded_row(1), 256);
    }

    #[test]
    fn the_image_age_says_what_to_write() {
        let whole = [0, 0, 100, 50];
        let this = [[10, 10, 5, 5]];
        let last = [[60, 30, 10, 10]];
        assert_eq!(to_write(1, &this, &last, whole), vec![[10, 10, 5, 5]]);
        let two = to_write(2, &this, &last, whole);
        assert_eq!(two.len(), 2);
        assert!(two.contains(&[10, 10, 5, 5]) && two.contains(&[60, 30, 10, 10]));
        for age in [0, 3, 9] {
            assert_eq!(to_write(age, &this, &last, whole), vec![whole]);
        }
        // Cut to the image (a resize shrank it); nothing changed: nothing written.
        assert_eq!(
            to_write(1, &[[90, 40, 30, 30]], &[], whole),
            vec![[90, 40, 10, 10]]
        );
        assert!(to_write(1, &[], &last, whole).is_empty());
    }

    #[test]
    fn a_rectangle_is_copied_between_pitches() {
        // A 7 x 5 texture in rows of 40 bytes (padded), into a 7 x 5 image in rows of 28 bytes.
        let (w, h) = (7usize, 5usize);
        let src: Vec<u8> = (0..40 * h).map(|i| (i % 251) as u8).collect();
        let mut dst = vec![0u8; 28 * h];
        copy_rect(&src, 40, &mut dst, 28, [2, 1, 3, 3]);
        for y in 0..h {
            for x in 0..w {
                let inside = (2..5).contains(&x) && (1..4).contains(&y);
                for c in 0..4 {
                    let want = if inside { src[y * 40 + 4 * x + c] } else { 0 };
                    assert_eq!(dst[y * 28 + 4 * x + c], want, "pixel ({x}, {y})");
                }
            }
        }
    }
}
