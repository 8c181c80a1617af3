//! PNG pictures of a field, one pixel per cell (optionally enlarged).
//!
//! Orientation: image column i is grid column i (x runs left → right, downslope), and image
//! row 0 is the LAST grid row (largest y), so y runs upwards as in the paper's figures.
//! Obstacle (solid) cells are grey (128, 128, 128). For thickness fields, cells thinner than
//! one grain diameter are purple (128, 0, 160), "grain-free" as in the paper's figures 10–17.
//! Non-finite values are drawn black.

/// How values map to colours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ColourScale {
    /// Thickness h (m): viridis from 0 to `max_m`; below `grain_free_below_m` purple.
    Thickness { max_m: f32, grain_free_below_m: f32 },
    /// Signed values (velocities, m/s): blue (−max_abs) – white (0) – red (+max_abs).
    Diverging { max_abs: f32 },
    /// 0/1 masks: 0 white, 1 dark (values ≥ 0.5 count as 1).
    Mask,
    /// Any other field: viridis from `min` to `max`.
    Sequential { min: f32, max: f32 },
}

pub const SOLID: [u8; 3] = [128, 128, 128];
pub const GRAIN_FREE: [u8; 3] = [128, 0, 160];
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

/// Normalises a scale denominator: positive and finite, else 1.
fn positive(x: f32) -> f32 {
    if x.is_finite() && x > 0.0 { x } else { 1.0 }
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
            } => {
                if value < grain_free_below_m {
                    GRAIN_FREE
                } else {
                    lerp_table(&VIRIDIS, value / positive(max_m))
                }
            }
            ColourScale::Diverging { max_abs } => {
                lerp_table(&DIVERGING, 0.5 + 0.5 * value / positive(max_abs))
            }
            ColourScale::Mask => {
                if value >= 0.5 {
                    MASK_ON
                } else {
                    MASK_OFF
                }
            }
            ColourScale::Sequential { min, max } => {
                let span = if max > min { max - min } else { 1.0 };
                lerp_table(&VIRIDIS, (value - min) / span)
            }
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
            max_m: finite()
                .fold(0.0, f32::max)
                .max(2.0 * grain_diameter_m as f32)
                .max(f32::MIN_POSITIVE),
            grain_free_below_m: grain_diameter_m as f32,
        },
        "u" | "v" | "velocity_x" | "velocity_y" => ColourScale::Diverging {
            max_abs: finite()
                .map(f32::abs)
                .fold(0.0, f32::max)
                .max(f32::MIN_POSITIVE),
        },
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
    encode_png_upscaled(data, rows, cols, solid, scale, 1)
}

/// Like [`encode_png`], each cell drawn as an `upscale` × `upscale` block (`upscale` ≥ 1).
pub fn encode_png_upscaled(
    data: &[f32],
    rows: usize,
    cols: usize,
    solid: &[bool],
    scale: ColourScale,
    upscale: usize,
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
    encode_rgb(&pixels, w, h)
}

/// PNG bytes of an 8-bit RGB image, rows top to bottom.
pub fn encode_rgb(pixels: &[u8], width: u32, height: u32) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().expect("PNG header of a valid size");
        writer
            .write_image_data(pixels)
            .expect("PNG data of the declared size");
        writer.finish().expect("PNG written to memory");
    }
    out
}
