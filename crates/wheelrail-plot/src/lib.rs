//! Figures of the wheel-rail toolkit (work in progress).
