//! Read access to 8-bit single-channel OpenCV images as a Rust slice, for the per-sample work
//! (edge profiles, ray marching) that would otherwise cross into OpenCV once per pixel read.

use opencv::core::{Mat, CV_8UC1};
use opencv::prelude::*;

use crate::error::VisionError;

/// A borrowed grey image: `width × height` bytes, row-major, no padding.
pub struct GreyView<'a> {
    data: &'a [u8],
    width: usize,
    height: usize,
}

impl<'a> GreyView<'a> {
    /// Views a continuous CV_8UC1 Mat of at least 2×2 pixels.
    pub fn new(mat: &'a Mat) -> Result<Self, VisionError> {
        if mat.typ() != CV_8UC1 || !mat.is_continuous() || mat.cols() < 2 || mat.rows() < 2 {
            return Err(VisionError::InvalidInput(
                "expected a continuous 8-bit grey image of at least 2×2 px".into(),
            ));
        }
        Ok(GreyView {
            data: mat.data_bytes()?,
            width: mat.cols() as usize,
            height: mat.rows() as usize,
        })
    }

    /// Image width, px (columns).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Image height, px (rows).
    pub fn height(&self) -> usize {
        self.height
    }

    /// The pixel nearest to (x, y), or `None` outside the image.
    pub fn nearest(&self, x: f64, y: f64) -> Option<u8> {
        let (c, r) = (x.round(), y.round());
        if c < 0.0 || r < 0.0 || c >= self.width as f64 || r >= self.height as f64 {
            return None;
        }
        Some(self.data[r as usize * self.width + c as usize])
    }

    /// Bilinear grey level at (x, y) (pixel centres at integers), clamped to the image.
    pub fn bilinear(&self, x: f64, y: f64) -> f64 {
        let x0 = x.floor().clamp(0.0, (self.width - 2) as f64);
        let y0 = y.floor().clamp(0.0, (self.height - 2) as f64);
        let (fx, fy) = ((x - x0).clamp(0.0, 1.0), (y - y0).clamp(0.0, 1.0));
        let i = y0 as usize * self.width + x0 as usize;
        let p = |k: usize| self.data[k] as f64;
        (1.0 - fy) * ((1.0 - fx) * p(i) + fx * p(i + 1))
            + fy * ((1.0 - fx) * p(i + self.width) + fx * p(i + self.width + 1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_interpolate_between_pixel_centres() {
        let mat = Mat::from_slice_2d(&[[0u8, 100], [50, 150]]).unwrap();
        let v = GreyView::new(&mat).unwrap();
        assert_eq!(v.bilinear(0.5, 0.5), 75.0);
        assert_eq!(v.bilinear(1.0, 0.0), 100.0);
        assert_eq!(v.nearest(0.6, 0.4), Some(100));
        assert_eq!(v.nearest(-0.6, 0.0), None);
        let colour = Mat::default();
        assert!(GreyView::new(&colour).is_err());
    }
}
