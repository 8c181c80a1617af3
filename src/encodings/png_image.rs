//! PNG pictures of a field, one pixel per cell (optionally enlarged).
//!
//! Orientation: image column i is grid column i (x runs left → right, downslope), and image
//! row 0 is the LAST grid row (largest y), so y runs upwards as in the paper's figures.
//! Obstacle (solid) cells are grey (128, 128, 128). For thickness fields, cells thinner than
//! one grain diameter are light grey (225, 225, 225), "grain-free" as in the paper's figures
//! 10–17: apart from viridis' dark purple low end, so a thin layer is never read as no
//! layer. Non-finite values are drawn black. The colour range is written into tEXt chunks
//! ([`encode_rgb_with_text`]) so that a program can read back what a colour means.

/// How values map to colours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ColourScale {
    /// Thickness h (m): viridis from `min_m` to `max_m`; below `grain_free_below_m` light
    /// grey ([`GRAIN_FREE`]).
    Thickness {
        min_m: f32,
        max_m: f32,
        grain_free_below_m: f32,
    },
    /// Signed values (velocities, m/s): blue (`min`) – white (the midpoint) – red (`max`);
    /// fitted scales are symmetric, so white is 0.
    Diverging { min: f32, max: f32 },
    /// 0/1 masks: 0 white, 1 dark (values ≥ 0.5 count as 1).
    Mask,
    /// Any other field: viridis from `min` to `max`.
    Sequential { min: f32, max: f32 },
}

pub const SOLID: [u8; 3] = [128, 128, 128];
pub const GRAIN_FREE: [u8; 3] = [225, 225, 225];
const NON_FINITE: [u8; 3] = [0, 0, 0];
const MASK_ON: [u8; 3] = [40, 40, 40];
const MASK_OFF: [u8; 3] = [255, 255, 255];

/// Viridis (matplotlib) sampled at 0, 0.1, …, 1; linearly interpolated in between.
const VIRIDIS: [[u8; 3]; 11] = [
    [68, 1, 84],
    [72, 36, 117],
    [65, 68, 135],
    [53, 95, 141],
    [42, 120, 142],
    [33, 145, 140],
    [34, 168, 132],
    [68, 191, 112],
    [122, 209, 81],
    [189, 223, 38],
    [253, 231, 37],
];

/// Blue – white – red for diverging fields.
const DIVERGING: [[u8; 3]; 3] = [[33, 102, 172], [247, 247, 247], [178, 24, 43]];

/// Linear interpolation in a colour table at t ∈ [0, 1] (clamped).
fn lerp_table(table: &[[u8; 3]], t: f32) -> [u8; 3] {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let x = t * (table.len() - 1) as f32;
    let i = (x.floor() as usize).min(table.len() - 2);
    let f = x - i as f32;
    let (a, b) = (table[i], table[i + 1]);
    std::array::from_fn(|k| (a[k] as f32 + f * (b[k] as f32 - a[k] as f32)).round() as u8)
}

/// Where `value` lies in [min, max] as a fraction (an empty range counts as [min, min + 1]).
fn fraction(value: f32, min: f32, max: f32) -> f32 {
    let span = if max > min { max - min } else { 1.0 };
    (value - min) / span
}

impl ColourScale {
    /// The colour of one fluid cell's value.
    pub fn colour(&self, value: f32) -> [u8; 3] {
        if !value.is_finite() {
            return NON_FINITE;
        }
        match *self {
            ColourScale::Thickness {
                max_m,
                grain_free_below_m,
                min_m,
            } => {
                if value < grain_free_below_m {
                    GRAIN_FREE
                } else {
                    lerp_table(&VIRIDIS, fraction(value, min_m, max_m))
                }
            }
            ColourScale::Diverging { min, max } => {
                lerp_table(&DIVERGING, fraction(value, min, max))
            }
            ColourScale::Mask => {
                if value >= 0.5 {
                    MASK_ON
                } else {
                    MASK_OFF
                }
            }
            ColourScale::Sequential { min, max } => lerp_table(&VIRIDIS, fraction(value, min, max)),
        }
    }

    /// The colour map's colour of `value`, grain-free or not (for colour bars).
    pub fn ramp(&self, value: f32) -> [u8; 3] {
        match *self {
            ColourScale::Thickness { min_m, max_m, .. } => self
                .with_range(min_m, max_m)
                .without_grain_free()
                .colour(value),
            _ => self.colour(value),
        }
    }

    fn without_grain_free(self) -> ColourScale {
        match self {
            ColourScale::Thickness { min_m, max_m, .. } => ColourScale::Thickness {
                min_m,
                max_m,
                grain_free_below_m: f32::NEG_INFINITY,
            },
            other => other,
        }
    }

    /// The values the colour map spans, (low end, high end); a mask spans 0 to 1.
    pub fn range(&self) -> (f32, f32) {
        match *self {
            ColourScale::Thickness { min_m, max_m, .. } => (min_m, max_m),
            ColourScale::Diverging { min, max } | ColourScale::Sequential { min, max } => {
                (min, max)
            }
            ColourScale::Mask => (0.0, 1.0),
        }
    }

    /// The same colour map over [lo, hi] (a fixed range so that pictures compare); a mask
    /// keeps its two colours.
    pub fn with_range(self, lo: f32, hi: f32) -> ColourScale {
        match self {
            ColourScale::Thickness {
                grain_free_below_m, ..
            } => ColourScale::Thickness {
                min_m: lo,
                max_m: hi,
                grain_free_below_m,
            },
            ColourScale::Diverging { .. } => ColourScale::Diverging { min: lo, max: hi },
            ColourScale::Sequential { .. } => ColourScale::Sequential { min: lo, max: hi },
            ColourScale::Mask => ColourScale::Mask,
        }
    }
}

/// A scale fitted to a field by name: `h`/`thickness` → [`ColourScale::Thickness`] up to the
/// field's maximum with the grain-free threshold at one grain diameter; `u`, `v` (and other
/// velocity names) → [`ColourScale::Diverging`] with the largest |value|; `static`,
/// `static_mask`, `solid` → [`ColourScale::Mask`]; anything else → min–max sequential.
pub fn auto_scale(field_name: &str, data: &[f32], grain_diameter_m: f64) -> ColourScale {
    let finite = || data.iter().copied().filter(|v| v.is_finite());
    match field_name {
        "h" | "thickness" => ColourScale::Thickness {
            min_m: 0.0,
            max_m: finite()
                .fold(0.0, f32::max)
                .max(2.0 * grain_diameter_m as f32)
                .max(f32::MIN_POSITIVE),
            grain_free_below_m: grain_diameter_m as f32,
        },
        "u" | "v" | "velocity_x" | "velocity_y" => {
            let max_abs = finite()
                .map(f32::abs)
                .fold(0.0, f32::max)
                .max(f32::MIN_POSITIVE);
            ColourScale::Diverging {
                min: -max_abs,
                max: max_abs,
            }
        }
        "static" | "static_mask" | "solid" => ColourScale::Mask,
        _ => {
            let min = finite().fold(f32::INFINITY, f32::min);
            let max = finite().fold(f32::NEG_INFINITY, f32::max);
            if min <= max {
                ColourScale::Sequential { min, max }
            } else {
                ColourScale::Sequential { min: 0.0, max: 1.0 }
            }
        }
    }
}

/// PNG (8-bit RGB) of a row-major field [rows][cols], one pixel per cell; see the module
/// documentation for orientation and colours. `solid` may be empty (no obstacles).
///
/// # Panics
/// If `rows` or `cols` is 0, or `data` (or a non-empty `solid`) does not have rows × cols
/// elements.
pub fn encode_png(
    data: &[f32],
    rows: usize,
    cols: usize,
    solid: &[bool],
    scale: ColourScale,
) -> Vec<u8> {
    encode_png_with_text(data, rows, cols, solid, scale, 1, &[])
}

/// Like [`encode_png`], each cell drawn as an `upscale` × `upscale` block (`upscale` ≥ 1),
/// with `text` as tEXt chunks (keyword, text).
pub fn encode_png_with_text(
    data: &[f32],
    rows: usize,
    cols: usize,
    solid: &[bool],
    scale: ColourScale,
    upscale: usize,
    text: &[(String, String)],
) -> Vec<u8> {
    assert!(rows > 0 && cols > 0, "an image needs at least one cell");
    assert_eq!(
        data.len(),
        rows * cols,
        "field length does not match its shape"
    );
    assert!(
        solid.is_empty() || solid.len() == rows * cols,
        "solid mask length does not match"
    );
    let k = upscale.max(1);
    let (width, height) = (cols * k, rows * k);
    let mut pixels = Vec::with_capacity(width * height * 3);
    let mut line = Vec::with_capacity(width * 3);
    for j in (0..rows).rev() {
        line.clear();
        for i in 0..cols {
            let idx = j * cols + i;
            let rgb = if solid.get(idx).copied().unwrap_or(false) {
                SOLID
            } else {
                scale.colour(data[idx])
            };
            for _ in 0..k {
                line.extend_from_slice(&rgb);
            }
        }
        for _ in 0..k {
            pixels.extend_from_slice(&line);
        }
    }
    let w = u32::try_from(width).expect("image width fits in u32");
    let h = u32::try_from(height).expect("image height fits in u32");
    encode_rgb_with_text(&pixels, w, h, text)
}

/// PNG bytes of an 8-bit RGB image, rows top to bottom.
pub fn encode_rgb(pixels: &[u8], width: u32, height: u32) -> Vec<u8> {
    encode_rgb_with_text(pixels, width, height, &[])
}

/// PNG bytes of an 8-bit RGB image with `text` as uncompressed Latin-1 tEXt chunks
/// (keyword 1–79 printable characters; non-Latin-1 text is replaced by '?').
pub fn encode_rgb_with_text(
    pixels: &[u8],
    width: u32,
    height: u32,
    text: &[(String, String)],
) -> Vec<u8> {
    let latin1 = |s: &str| -> String {
        s.chars()
            .map(|c| if (c as u32) < 256 { c } else { '?' })
            .collect()
    };
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        for (keyword, value) in text {
            encoder
                .add_text_chunk(latin1(keyword), latin1(value))
                .expect("tEXt keywords are chuteflow's own, 1-79 Latin-1 characters");
        }
        let mut writer = encoder.write_header().expect("PNG header of a valid size");
        writer
            .write_image_data(pixels)
            .expect("PNG data of the declared size");
        writer.finish().expect("PNG written to memory");
    }
    out
}
