//! Floor-plan geometry in metres. Only `+ - * / sqrt` are used so results are
//! bit-identical natively and in wasm (no libm transcendental functions).

use serde::{Deserialize, Serialize};

/// A point on the floor plan: `x` east, `y` south (VirtualHome's x and z).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "[f64; 2]", into = "[f64; 2]")]
pub struct Vec2 {
    pub x: f64,
    pub y: f64,
}

impl From<[f64; 2]> for Vec2 {
    fn from(a: [f64; 2]) -> Self {
        Vec2 { x: a[0], y: a[1] }
    }
}
impl From<Vec2> for [f64; 2] {
    fn from(v: Vec2) -> Self {
        [v.x, v.y]
    }
}

impl Vec2 {
    pub const fn new(x: f64, y: f64) -> Self {
        Vec2 { x, y }
    }
    pub fn dist(self, o: Vec2) -> f64 {
        let (dx, dy) = (self.x - o.x, self.y - o.y);
        (dx * dx + dy * dy).sqrt()
    }
    /// The point `d` metres from `self` towards `o` (callers ensure `d < dist`).
    pub fn towards(self, o: Vec2, d: f64) -> Vec2 {
        let len = self.dist(o);
        if len <= 0.0 {
            return o;
        }
        let t = d / len;
        Vec2::new(self.x + (o.x - self.x) * t, self.y + (o.y - self.y) * t)
    }
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

/// An axis-aligned rectangle `[x0, x1] × [y0, y1]`, serialised as `[x0, y0, x1, y1]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "[f64; 4]", into = "[f64; 4]")]
pub struct Rect {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl From<[f64; 4]> for Rect {
    fn from(a: [f64; 4]) -> Self {
        Rect { x0: a[0], y0: a[1], x1: a[2], y1: a[3] }
    }
}
impl From<Rect> for [f64; 4] {
    fn from(r: Rect) -> Self {
        [r.x0, r.y0, r.x1, r.y1]
    }
}

impl Rect {
    pub const fn new(x0: f64, y0: f64, x1: f64, y1: f64) -> Self {
        Rect { x0, y0, x1, y1 }
    }
    pub fn centered(c: Vec2, w: f64, h: f64) -> Self {
        Rect::new(c.x - w / 2.0, c.y - h / 2.0, c.x + w / 2.0, c.y + h / 2.0)
    }
    pub fn center(&self) -> Vec2 {
        Vec2::new((self.x0 + self.x1) / 2.0, (self.y0 + self.y1) / 2.0)
    }
    pub fn width(&self) -> f64 {
        self.x1 - self.x0
    }
    pub fn height(&self) -> f64 {
        self.y1 - self.y0
    }
    /// Finite with positive width and height.
    pub fn is_valid(&self) -> bool {
        [self.x0, self.y0, self.x1, self.y1].iter().all(|v| v.is_finite())
            && self.x1 > self.x0
            && self.y1 > self.y0
    }
    pub fn contains(&self, p: Vec2, tol: f64) -> bool {
        p.x >= self.x0 - tol && p.x <= self.x1 + tol && p.y >= self.y0 - tol && p.y <= self.y1 + tol
    }
    pub fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
    pub fn expand(&self, m: f64) -> Rect {
        Rect::new(self.x0 - m, self.y0 - m, self.x1 + m, self.y1 + m)
    }
    pub fn clamp(&self, p: Vec2, margin: f64) -> Vec2 {
        let mx = margin.min(self.width() / 2.0);
        let my = margin.min(self.height() / 2.0);
        Vec2::new(p.x.clamp(self.x0 + mx, self.x1 - mx), p.y.clamp(self.y0 + my, self.y1 - my))
    }
    /// The segment two rectangles share when they touch along an edge (within `tol`),
    /// as its two end points; `None` if they share less than `min_len` metres.
    pub fn shared_edge(&self, o: &Rect, tol: f64, min_len: f64) -> Option<(Vec2, Vec2)> {
        let ox0 = self.x0.max(o.x0);
        let ox1 = self.x1.min(o.x1);
        let oy0 = self.y0.max(o.y0);
        let oy1 = self.y1.min(o.y1);
        if ox1 - ox0 >= min_len {
            for (a, b) in [(self.y1, o.y0), (self.y0, o.y1)] {
                if (a - b).abs() <= tol {
                    let y = (a + b) / 2.0;
                    return Some((Vec2::new(ox0, y), Vec2::new(ox1, y)));
                }
            }
        }
        if oy1 - oy0 >= min_len {
            for (a, b) in [(self.x1, o.x0), (self.x0, o.x1)] {
                if (a - b).abs() <= tol {
                    let x = (a + b) / 2.0;
                    return Some((Vec2::new(x, oy0), Vec2::new(x, oy1)));
                }
            }
        }
        None
    }
}
