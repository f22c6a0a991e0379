//! Text the way the charts mean it. plotters' own ab_glyph renderer drops each glyph's left
//! side bearing and truncates every advance to whole pixels, which spaces small text unevenly
//! ("2· 5"); [`GlyphText`] wraps a backend and lays glyphs out at their real positions. The same
//! layout, without pixels, gives [`text_boxes`]: where every piece of text of a figure lands,
//! so a test can prove none leaves the canvas.

use super::{Figure, register_fonts};
use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use plotters::prelude::*;
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind, FontStyle,
};
use std::cell::RefCell;
use std::rc::Rc;
use std::sync::OnceLock;

/// The embedded face for a style (regular, bold or oblique DejaVu Sans).
fn face(style: FontStyle) -> &'static FontRef<'static> {
    static FACES: OnceLock<[FontRef<'static>; 3]> = OnceLock::new();
    let faces = FACES.get_or_init(|| {
        // The dejavu crate's bytes are valid fonts.
        let load = |b: &'static [u8]| FontRef::try_from_slice(b).expect("embedded DejaVu font");
        [
            load(dejavu::sans::regular()),
            load(dejavu::sans::bold()),
            load(dejavu::sans::oblique()),
        ]
    });
    match style {
        FontStyle::Bold => &faces[1],
        FontStyle::Italic | FontStyle::Oblique => &faces[2],
        FontStyle::Normal => &faces[0],
    }
}

/// Calls `ink(x, y, coverage)` for every pixel of `text` drawn with `style` anchored at `pos`,
/// in canvas coordinates. Anchors, rotation and the vertical placement are plotters' (the box
/// is the advance width by size/1.24, the baseline at size/2), so layouts computed from
/// `estimate_text_size` still hold; only the glyphs' horizontal positions are corrected.
fn lay_out<S: BackendTextStyle>(
    text: &str,
    style: &S,
    pos: BackendCoord,
    mut ink: impl FnMut(i32, i32, f32),
) {
    let font = face(style.style());
    let size = style.size() as f32;
    let scaled = font.as_scaled(PxScale::from(size));
    let mut width = 0.0f32;
    let mut prev = None;
    let mut placed = Vec::with_capacity(text.len());
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            width += scaled.kern(p, id);
        }
        placed.push((id, width));
        width += scaled.h_advance(id);
        prev = Some(id);
    }
    let (w, h) = (width as i32, (size / 1.24) as i32);
    let dx = match style.anchor().h_pos {
        HPos::Left => 0,
        HPos::Right => -w,
        HPos::Center => -w / 2,
    };
    let dy = match style.anchor().v_pos {
        VPos::Top => 0,
        VPos::Center => -h / 2,
        VPos::Bottom => -h,
    };
    let trans = style.transform();
    for (id, x) in placed {
        let glyph = id.with_scale_and_position(PxScale::from(size), point(x, size / 2.0));
        if let Some(outline) = font.outline_glyph(glyph) {
            let b = outline.px_bounds();
            outline.draw(|gx, gy, cov| {
                let (lx, ly) = (
                    b.min.x as i32 + gx as i32 + dx,
                    b.min.y as i32 + gy as i32 + dy,
                );
                let (tx, ty) = trans.transform(lx, ly);
                ink(pos.0 + tx, pos.1 + ty, cov);
            });
        }
    }
}

/// A backend that draws text with [`lay_out`] and everything else with the backend it wraps.
pub struct GlyphText<B>(pub B);

impl<B: DrawingBackend> DrawingBackend for GlyphText<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.0.get_size()
    }
    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.ensure_prepared()
    }
    fn present(&mut self) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.present()
    }
    fn draw_pixel(
        &mut self,
        p: BackendCoord,
        c: BackendColor,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.draw_pixel(p, c)
    }
    fn draw_line<S: BackendStyle>(
        &mut self,
        a: BackendCoord,
        b: BackendCoord,
        s: &S,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.draw_line(a, b, s)
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        a: BackendCoord,
        b: BackendCoord,
        s: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.draw_rect(a, b, s, fill)
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        s: &S,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.draw_path(path, s)
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        c: BackendCoord,
        r: u32,
        s: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.draw_circle(c, r, s, fill)
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        v: I,
        s: &S,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.fill_polygon(v, s)
    }
    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.0.blit_bitmap(pos, size, src)
    }
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        let colour = style.color();
        if colour.alpha == 0.0 {
            return Ok(());
        }
        let (w, h) = self.get_size();
        let mut result = Ok(());
        lay_out(text, style, pos, |x, y, cov| {
            if result.is_ok() && cov > 0.0 && x >= 0 && y >= 0 && x < w as i32 && y < h as i32 {
                let c = BackendColor {
                    alpha: colour.alpha * f64::from(cov.min(1.0)),
                    rgb: colour.rgb,
                };
                result = self.0.draw_pixel((x, y), c);
            }
        });
        result
    }
}

/// Where one piece of text landed: its string and the box of its ink, in canvas pixels
/// (inclusive corners).
#[derive(Debug, Clone, PartialEq)]
pub struct TextBox {
    /// The text.
    pub text: String,
    /// Top-left and bottom-right inked pixels.
    pub min: (i32, i32),
    pub max: (i32, i32),
}

impl TextBox {
    /// Whether the box lies inside a canvas of `size` pixels.
    pub fn inside(&self, (w, h): (u32, u32)) -> bool {
        self.min.0 >= 0 && self.min.1 >= 0 && self.max.0 < w as i32 && self.max.1 < h as i32
    }
}

/// A backend that draws nothing and records where text would go.
struct Recorder {
    size: (u32, u32),
    boxes: Rc<RefCell<Vec<TextBox>>>,
}

impl DrawingBackend for Recorder {
    type ErrorType = std::convert::Infallible;

    fn get_size(&self) -> (u32, u32) {
        self.size
    }
    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        Ok(())
    }
    fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        Ok(())
    }
    fn draw_pixel(
        &mut self,
        _: BackendCoord,
        _: BackendColor,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        Ok(())
    }
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
        let (mut min, mut max) = ((i32::MAX, i32::MAX), (i32::MIN, i32::MIN));
        lay_out(text, style, pos, |x, y, cov| {
            if cov > 0.25 {
                min = (min.0.min(x), min.1.min(y));
                max = (max.0.max(x), max.1.max(y));
            }
        });
        if min.0 <= max.0 {
            self.boxes.borrow_mut().push(TextBox {
                text: text.to_string(),
                min,
                max,
            });
        }
        Ok(())
    }
}

/// Every piece of text `fig` draws, with where its ink lands.
pub fn text_boxes(fig: &impl Figure) -> Vec<TextBox> {
    register_fonts();
    let boxes = Rc::new(RefCell::new(Vec::new()));
    let root = Recorder {
        size: fig.size(),
        boxes: Rc::clone(&boxes),
    }
    .into_drawing_area();
    // The recorder cannot fail; a figure that gives up early has still recorded what it drew.
    let _ = fig.draw(&root);
    drop(root);
    boxes.take()
}
