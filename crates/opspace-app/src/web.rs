//! Browser glue: the page URL, downloads and uploads, and the JSON seam for tests.

use std::cell::RefCell;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

thread_local! {
    /// A finished upload: the design's text, where it came from and what keeping its meshes
    /// for a reload said, or why there is none.
    static UPLOADED: RefCell<Option<Upload>> = const { RefCell::new(None) };
    /// The fragment a `hashchange` brought (a link pasted into the address bar).
    static NEW_HASH: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Listens for `hashchange`: a link pasted into an open tab changes only the fragment,
/// and the page must load its design. (`history.replaceState`, which the session uses to
/// keep the fragment in step, fires no `hashchange`.)
pub fn watch_hash() {
    let Some(window) = web_sys::window() else {
        return;
    };
    let on_change = Closure::<dyn FnMut()>::new(move || {
        let hash = web_sys::window().and_then(|w| w.location().hash().ok());
        NEW_HASH.with(|h| *h.borrow_mut() = hash);
    });
    if let Err(e) =
        window.add_event_listener_with_callback("hashchange", on_change.as_ref().unchecked_ref())
    {
        log::warn!("hashchange not watched: {e:?}");
    }
    on_change.forget();
}

/// A fragment that arrived since the last call (a link pasted into an open tab).
#[must_use]
pub fn take_hash() -> Option<String> {
    NEW_HASH.with(|h| h.borrow_mut().take())
}

/// Puts the design in the address bar's fragment without a new history entry, so that a
/// reload or a bookmark shows it.
pub fn set_url_design(json: &str) {
    let Some(window) = web_sys::window() else {
        return;
    };
    let link = link_to(&window, json);
    if let Ok(history) = window.history() {
        if let Err(e) = history.replace_state_with_url(&JsValue::NULL, "", Some(&link)) {
            log::warn!("address bar not updated: {e:?}");
        }
    }
}

fn link_to(window: &web_sys::Window, json: &str) -> String {
    let loc = window.location();
    format!(
        "{}{}{}",
        loc.origin().unwrap_or_default(),
        loc.pathname().unwrap_or_default(),
        crate::link::fragment_of(json)
    )
}

/// `window.opspace_state()`: the current design and metrics as JSON.
#[wasm_bindgen]
pub fn opspace_state() -> String {
    crate::state_snapshot()
}

/// The design the page URL's fragment holds, if any ([`crate::link`]).
#[must_use]
pub fn design_from_url() -> Option<Result<String, String>> {
    let hash = web_sys::window()?.location().hash().ok()?;
    crate::link::design_of_fragment(&hash)
}

/// The built-in design named in the page URL (`#preset=<name>`), if any.
#[must_use]
pub fn preset_from_url() -> Option<String> {
    let hash = web_sys::window()?.location().hash().ok()?;
    hash.strip_prefix("#preset=").map(str::to_owned)
}

/// Copies a link to this page with the design `json` in its fragment to the clipboard,
/// and puts it in the address bar too (so that a reload shows the same design); what the
/// status line says.
#[must_use]
pub fn copy_share_link(ctx: &egui::Context, json: &str) -> String {
    let Some(window) = web_sys::window() else {
        return "no window to link to".to_owned();
    };
    set_url_design(json);
    ctx.copy_text(link_to(&window, json));
    "link copied".to_owned()
}

/// Offers `text` as a file download (JSON).
pub fn download(name: &str, text: &str) {
    download_bytes(name, "application/json", text.as_bytes());
}

/// Offers `bytes` as a file download of type `mime`.
pub fn download_bytes(name: &str, mime: &str, bytes: &[u8]) {
    let array = js_sys::Uint8Array::from(bytes);
    let parts = js_sys::Array::of1(&array);
    let opts = web_sys::BlobPropertyBag::new();
    opts.set_type(mime);
    if let Ok(blob) = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &opts) {
        download_blob(name, &blob);
    }
}

/// Rasterises the SVG `svg` in the browser (an image drawn on a canvas `width` pixels
/// wide) and offers it as the PNG download `name` once drawn.
///
/// # Errors
/// A one-line reason where the page has no document or canvas.
pub fn download_png_of_svg(name: &str, svg: &str, width: u32) -> Result<(), String> {
    use wasm_bindgen::closure::Closure;
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let parts = js_sys::Array::of1(&JsValue::from_str(svg));
    let opts = web_sys::BlobPropertyBag::new();
    opts.set_type("image/svg+xml");
    let blob = web_sys::Blob::new_with_str_sequence_and_options(&parts, &opts)
        .map_err(|e| format!("the SVG: {e:?}"))?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(|e| format!("{e:?}"))?;
    let image = web_sys::HtmlImageElement::new().map_err(|e| format!("{e:?}"))?;
    let canvas: web_sys::HtmlCanvasElement = document
        .create_element("canvas")
        .map_err(|e| format!("{e:?}"))?
        .dyn_into()
        .map_err(|_| "no canvas")?;
    let name = name.to_owned();
    let source = image.clone();
    let svg_url = url.clone();
    let onload = Closure::once_into_js(move || {
        if let Err(e) = web_sys::Url::revoke_object_url(&svg_url) {
            log::warn!("SVG URL not revoked: {e:?}");
        }
        let (w, h) = (
            source.natural_width().max(1),
            source.natural_height().max(1),
        );
        let height = (f64::from(width) * f64::from(h) / f64::from(w))
            .round()
            .max(1.0);
        canvas.set_width(width);
        canvas.set_height(height as u32);
        let Some(context) = canvas
            .get_context("2d")
            .ok()
            .flatten()
            .and_then(|c| c.dyn_into::<web_sys::CanvasRenderingContext2d>().ok())
        else {
            log::warn!("PNG export: no 2-D canvas context");
            return;
        };
        if let Err(e) = context.draw_image_with_html_image_element_and_dw_and_dh(
            &source,
            0.0,
            0.0,
            f64::from(width),
            height,
        ) {
            log::warn!("PNG export: {e:?}");
            return;
        }
        let done = Closure::once_into_js(move |blob: JsValue| {
            let Ok(blob) = blob.dyn_into::<web_sys::Blob>() else {
                log::warn!("PNG export: the canvas gave no image");
                return;
            };
            download_blob(&name, &blob);
        });
        if let Err(e) = canvas.to_blob(done.unchecked_ref()) {
            log::warn!("PNG export: {e:?}");
        }
    });
    image.set_onload(Some(onload.unchecked_ref()));
    image.set_src(&url);
    Ok(())
}

/// Offers `blob` as the file download `name`.
fn download_blob(name: &str, blob: &web_sys::Blob) {
    let Some(document) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let Ok(url) = web_sys::Url::create_object_url_with_blob(blob) else {
        return;
    };
    if let Ok(a) = document.create_element("a") {
        if let Ok(a) = a.dyn_into::<web_sys::HtmlAnchorElement>() {
            a.set_href(&url);
            a.set_download(name);
            a.click();
        }
    }
    // Revoked once the browser has read it: revoking at once can cancel the download.
    let revoke = wasm_bindgen::closure::Closure::once_into_js(move || {
        if let Err(e) = web_sys::Url::revoke_object_url(&url) {
            log::warn!("download URL not revoked: {e:?}");
        }
    });
    let later = web_sys::window().map(|w| {
        w.set_timeout_with_callback_and_timeout_and_arguments_0(revoke.unchecked_ref(), 60_000)
    });
    if let Some(Err(e)) = later {
        log::warn!("download URL kept: {e:?}");
    }
}

/// Opens a file chooser for a design file or a URDF, with the URDF's mesh files beside it
/// if the user picks them too (several files), or with `folder` for a robot's whole folder
/// (its URDF, the shallowest `.urdf` in it, and its meshes with their paths in the folder);
/// the design's text arrives through [`take_upload`], the meshes go to
/// [`crate::meshes::set_uploaded`], and a frame is asked of `ctx` to take them.
pub fn upload(ctx: &egui::Context, folder: bool) {
    let Some(document) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let Ok(input) = document.create_element("input") else {
        return;
    };
    let Ok(input) = input.dyn_into::<web_sys::HtmlInputElement>() else {
        return;
    };
    input.set_type("file");
    input.set_multiple(true);
    if folder {
        if let Err(e) = input.set_attribute("webkitdirectory", "") {
            log::warn!("no folder chooser: {e:?}");
        }
    } else {
        input.set_accept(".json,.urdf,.xml,.stl,.dae,.obj,application/json");
    }
    let chooser = input.clone();
    let ctx = ctx.clone();
    let on_change = Closure::<dyn FnMut()>::new(move || {
        let Some(list) = chooser.files() else {
            return;
        };
        let files: Vec<web_sys::File> = (0..list.length()).filter_map(|i| list.get(i)).collect();
        let ctx = ctx.clone();
        wasm_bindgen_futures::spawn_local(async move {
            // The meshes first, so that the design's frame finds them.
            let mut design: Option<(String, web_sys::File)> = None;
            let mut meshes = Vec::new();
            for file in files {
                // In a folder, the path from the chosen folder ("arm/meshes/link.stl").
                let path = js_sys::Reflect::get(&file, &JsValue::from_str("webkitRelativePath"))
                    .ok()
                    .and_then(|v| v.as_string())
                    .filter(|p| !p.is_empty())
                    .unwrap_or_else(|| file.name());
                let lower = path.to_ascii_lowercase();
                if [".stl", ".dae", ".obj"].iter().any(|e| lower.ends_with(e)) {
                    if let Ok(buffer) =
                        wasm_bindgen_futures::JsFuture::from(file.array_buffer()).await
                    {
                        meshes.push((path, js_sys::Uint8Array::new(&buffer).to_vec()));
                    }
                } else if folder {
                    let depth = |p: &str| p.matches('/').count();
                    let better = design.as_ref().is_none_or(|(d, _)| depth(&path) < depth(d));
                    if lower.ends_with(".urdf") && better {
                        design = Some((path, file));
                    }
                } else if design.is_none() {
                    design = Some((path, file));
                }
            }
            let got = match design {
                Some((path, file)) => {
                    match wasm_bindgen_futures::JsFuture::from(file.text()).await {
                        Ok(text) => Ok((
                            text.as_string().unwrap_or_default(),
                            if folder {
                                path
                            } else {
                                "the uploaded file".to_owned()
                            },
                        )),
                        Err(e) => Err(format!("{path} could not be read: {e:?}")),
                    }
                }
                None => Err("the chosen folder holds no .urdf file".to_owned()),
            };
            crate::meshes::set_uploaded(meshes);
            let got = got.map(|(text, source)| (text, source, keep_uploads()));
            UPLOADED.with(|u| *u.borrow_mut() = Some(got));
            // An idle page draws no frame by itself: ask for the one that takes it.
            ctx.request_repaint();
        });
    });
    input.set_onchange(Some(on_change.as_ref().unchecked_ref()));
    on_change.forget();
    input.click();
}

/// A finished upload: the design's text, where it came from and a note on its meshes (`None`
/// when they are kept for a reload), or why none came.
pub type Upload = Result<(String, String, Option<String>), String>;

/// The storage key of the uploaded meshes.
const KEPT_MESHES: &str = "opspace.uploaded_meshes";

/// Keeps the uploaded meshes in the page's storage for the next load; a note when they
/// cannot be kept (over [`crate::meshes::KEPT_LIMIT`], or no storage).
fn keep_uploads() -> Option<String> {
    let storage = web_sys::window().and_then(|w| w.local_storage().ok().flatten());
    let Some(storage) = storage else {
        return Some("the page has no storage: uploaded meshes are not kept for a reload".into());
    };
    match crate::meshes::kept_uploads() {
        Ok(text) => match storage.set_item(KEPT_MESHES, &text) {
            Ok(()) => None,
            Err(e) => {
                let _ = storage.remove_item(KEPT_MESHES);
                Some(format!(
                    "the uploaded meshes are not kept for a reload: {e:?}"
                ))
            }
        },
        Err(chars) => {
            let _ = storage.remove_item(KEPT_MESHES);
            Some(format!(
                "the uploaded meshes ({:.1} M characters packed) are over the {} M the page \
                 keeps: after a reload their links are drawn without them",
                chars as f64 / 1e6,
                crate::meshes::KEPT_LIMIT / 1_000_000
            ))
        }
    }
}

/// Puts back the meshes the last upload kept (before the kept session draws its robot).
pub fn restore_uploads() {
    let text = web_sys::window()
        .and_then(|w| w.local_storage().ok().flatten())
        .and_then(|s| s.get_item(KEPT_MESHES).ok().flatten());
    if let Some(text) = text {
        match crate::meshes::restore_uploads(&text) {
            Ok(n) => log::info!("{n} uploaded meshes restored"),
            Err(e) => log::warn!("{e}; the kept meshes are not used"),
        }
    }
}

/// A finished upload, once.
#[must_use]
pub fn take_upload() -> Option<Upload> {
    UPLOADED.with(|u| u.borrow_mut().take())
}
