//! SVG drawing.
