//! Entry points of OpSpace Explorer: the native `main` and the wasm32 start.

#![cfg_attr(not(debug_assertions), windows_subsystem = "windows")]

#[cfg(not(target_arch = "wasm32"))]
fn main() -> eframe::Result {
    env_logger::init();
    // `--preset NAME` opens on a built-in design instead of the last session's, a FILE on
    // a URDF or a design file; `--package NAME=DIR` says where a URDF's package:// meshes
    // are.
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        print(&format!(
            "OpSpace Explorer {}: the dynamic performance of robot arms, planar and \
             spatial (Khatib & Burdick 1986)\n\n\
             Usage: opspace-app [--preset NAME] [--package NAME=DIR]... [FILE]\n\n\
             Arguments:\n  FILE                a URDF or a design file to open\n\n\
             Options:\n  --preset NAME       open on a built-in design ({}) instead of the last session\n  \
             --package NAME=DIR  where a URDF's package://NAME/... meshes are (also searched: \
             the folders above the URDF)\n  \
             -h, --help          print this help\n  -V, --version       print the version\n\n\
             Press ? in the window for the keyboard shortcuts.",
            env!("CARGO_PKG_VERSION"),
            opspace::model::all_preset_names().join(", ")
        ));
        return Ok(());
    }
    if args.iter().any(|a| a == "--version" || a == "-V") {
        print(&format!("opspace-app {}", env!("CARGO_PKG_VERSION")));
        return Ok(());
    }
    let fail = |message: String| -> ! {
        eprintln!("error: {message}");
        std::process::exit(2);
    };
    let (mut preset, mut packages, mut file) = (None, Vec::new(), None);
    let mut rest = args.iter();
    while let Some(a) = rest.next() {
        match a.as_str() {
            "--preset" => preset = Some(rest.next().cloned().unwrap_or_default()),
            "--package" => {
                let v = rest.next().cloned().unwrap_or_default();
                match v.split_once('=') {
                    Some((name, dir)) if !name.is_empty() && std::path::Path::new(dir).is_dir() => {
                        packages.push((name.to_owned(), std::path::PathBuf::from(dir)));
                    }
                    _ => fail(format!("--package: {v:?}: give NAME=DIR with DIR a folder")),
                }
            }
            other if other.starts_with('-') => fail(format!(
                "{other}: unexpected argument (opspace-app --help lists them)"
            )),
            path if file.is_none() => file = Some(path.to_owned()),
            extra => fail(format!("{extra}: one FILE at most")),
        }
    }
    let _ = opspace_app::meshes::PACKAGES.set(packages);
    let known = opspace::model::all_preset_names();
    let preset: Option<&'static str> = match preset {
        Some(name) => match known.iter().find(|p| **p == name) {
            Some(p) => Some(p),
            None => fail(format!(
                "--preset: unknown name {name:?}; known: {}",
                known.join(", ")
            )),
        },
        None => None,
    };
    let file = file.map(|path| match std::fs::read_to_string(&path) {
        Ok(text) => (path, text),
        Err(e) => fail(format!("{path}: cannot be read ({e})")),
    });
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1440.0, 900.0])
            .with_title("OpSpace Explorer"),
        // For the meshes' "depth buffer (GPU)" renderer.
        depth_buffer: 24,
        ..Default::default()
    };
    eframe::run_native(
        "OpSpace Explorer",
        options,
        Box::new(move |cc| {
            let mut app = opspace_app::ExplorerApp::new(cc);
            // The meshes through the depth buffer from the start (for measuring the two
            // renderers, `scripts/native-smoke.sh`).
            if std::env::var_os("OPSPACE_GL_MESHES").is_some_and(|v| v == "1") {
                app.set_depth_buffer(true);
            }
            if let Some(path) = std::env::var_os("OPSPACE_SNAPSHOT") {
                app.write_snapshots_to(path.into());
            }
            if let Some(name) = preset {
                // Valid by construction (the core's tests); an error leaves the restored
                // design in place, and says so in the panel.
                app.start_on_preset(name);
            }
            if let Some((path, text)) = file {
                // A file the core refuses leaves the design shown and says why.
                app.open_text(&text, &path);
            }
            Ok(Box::new(app))
        }),
    )
}

/// Help and version text on stdout (a closed stdout leaves nothing to tell).
#[cfg(not(target_arch = "wasm32"))]
fn print(text: &str) {
    use std::io::Write;
    if writeln!(std::io::stdout(), "{text}").is_err() {
        // Nowhere to write: the exit status is still 0, as for any help request.
    }
}

#[cfg(target_arch = "wasm32")]
fn main() {
    use eframe::wasm_bindgen::JsCast as _;
    eframe::WebLogger::init(log::LevelFilter::Warn).ok();
    wasm_bindgen_futures::spawn_local(async {
        let document = web_sys::window().and_then(|w| w.document());
        let Some(document) = document else { return };
        let Some(canvas) = document
            .get_element_by_id("the_canvas_id")
            .and_then(|c| c.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            return;
        };
        // egui anti-aliases its own geometry (feathering): the browser's default 4× MSAA
        // framebuffer would only multiply the rasteriser's work and add a resolve per frame.
        // eframe asks the canvas for "webgl2" without attributes and gets this context.
        let attributes = js_sys::Object::new();
        // Either failing only costs speed (eframe then gets the default context): say so.
        if let Err(e) = js_sys::Reflect::set(&attributes, &"antialias".into(), &false.into()) {
            log::warn!("WebGL attributes not set: {e:?}");
        }
        if let Err(e) = canvas.get_context_with_context_options("webgl2", &attributes) {
            log::warn!("no WebGL2 context without MSAA: {e:?}");
        }
        let options = eframe::WebOptions {
            // Dithering hides banding in smooth gradients; the explorer has none worth it
            // and the rasteriser pays for it on every pixel.
            dithering: false,
            ..eframe::WebOptions::default()
        };
        let start = eframe::WebRunner::new()
            .start(
                canvas,
                options,
                Box::new(|cc| Ok(Box::new(opspace_app::ExplorerApp::new(cc)))),
            )
            .await;
        if let Some(loading) = document.get_element_by_id("loading_text") {
            match start {
                Ok(()) => loading.remove(),
                Err(e) => loading.set_inner_html(&format!("<p>The app has crashed: {e:?}</p>")),
            }
        }
    });
}
