//! Id images: what a renderer returns, and the pixel counting that
//! visibility and occlusion are made of.

use rustc_hash::FxHashMap;

/// No body at this pixel.
pub const BACKGROUND: u32 = 0;

/// A rectangle of pixels, `x0 <= u < x1`, `y0 <= v < y1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PixelRect {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// One past the last column.
    pub x1: u32,
    /// One past the last row.
    pub y1: u32,
}

impl PixelRect {
    /// Does it hold no pixel?
    pub fn is_empty(&self) -> bool {
        self.x0 >= self.x1 || self.y0 >= self.y1
    }

    /// Does it hold pixel `(u, v)`?
    pub fn contains(&self, u: u32, v: u32) -> bool {
        u >= self.x0 && u < self.x1 && v >= self.y0 && v < self.y1
    }
}

/// One id and one depth per pixel, row-major from the top-left.
#[derive(Clone, Debug, PartialEq)]
pub struct IdImage {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// The id of the nearest body per pixel ([`BACKGROUND`] for none).
    pub ids: Vec<u32>,
    /// Its depth along the optical axis (`f32::INFINITY` for none).
    pub depth: Vec<f32>,
}

impl IdImage {
    /// An empty image.
    pub fn new(width: u32, height: u32) -> IdImage {
        let n = width as usize * height as usize;
        IdImage {
            width,
            height,
            ids: vec![BACKGROUND; n],
            depth: vec![f32::INFINITY; n],
        }
    }

    /// The id at pixel `(u, v)`.
    pub fn id(&self, u: u32, v: u32) -> u32 {
        self.ids[v as usize * self.width as usize + u as usize]
    }

    /// How many pixels show `id`.
    pub fn count(&self, id: u32) -> usize {
        self.ids.iter().filter(|&&i| i == id).count()
    }

    /// Pixels per id (background left out).
    pub fn counts(&self) -> FxHashMap<u32, usize> {
        let mut m = FxHashMap::default();
        for &i in &self.ids {
            if i != BACKGROUND {
                *m.entry(i).or_insert(0) += 1;
            }
        }
        m
    }
}
