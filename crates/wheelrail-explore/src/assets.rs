//! The page's files, embedded in the binary with `include_bytes!` (no CDN, no build step):
//! hand-written ES modules, a style sheet, and uPlot 1.6.32 (MIT, vendored from npm with its
//! licence in `assets/LICENSE-uPlot`).

/// An embedded file: its name under `/assets/`, MIME type and bytes.
pub struct Asset {
    /// The name under `/assets/`.
    pub name: &'static str,
    /// The Content-Type.
    pub mime: &'static str,
    /// The bytes.
    pub bytes: &'static [u8],
}

/// The page itself, served at `/`.
pub const INDEX: &[u8] = include_bytes!("../assets/index.html");

/// The files under `/assets/`.
pub const ASSETS: [Asset; 6] = [
    Asset {
        name: "app.js",
        mime: "text/javascript; charset=utf-8",
        bytes: include_bytes!("../assets/app.js"),
    },
    Asset {
        name: "raster.js",
        mime: "text/javascript; charset=utf-8",
        bytes: include_bytes!("../assets/raster.js"),
    },
    Asset {
        name: "style.css",
        mime: "text/css; charset=utf-8",
        bytes: include_bytes!("../assets/style.css"),
    },
    Asset {
        name: "uplot-1.6.32.min.js",
        mime: "text/javascript; charset=utf-8",
        bytes: include_bytes!("../assets/uplot-1.6.32.min.js"),
    },
    Asset {
        name: "uplot-1.6.32.min.css",
        mime: "text/css; charset=utf-8",
        bytes: include_bytes!("../assets/uplot-1.6.32.min.css"),
    },
    Asset {
        name: "LICENSE-uPlot",
        mime: "text/plain; charset=utf-8",
        bytes: include_bytes!("../assets/LICENSE-uPlot"),
    },
];

/// The asset of a name, if any.
pub fn asset(name: &str) -> Option<&'static Asset> {
    ASSETS.iter().find(|a| a.name == name)
}
