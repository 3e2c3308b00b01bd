//! The explorer's Web Worker (Trunk builds it beside the page, `web/index.html`): each
//! worker is its own copy of the core, started by the page with
//! `new Worker("opspace-worker_loader.js")`. A message to it is a task of a capability map
//! (text, [`opspace::workspace::task::MapTask`]); it answers each with the reply's bytes,
//! transferred as an `ArrayBuffer` (no copy, no shared memory). Once started it says
//! "ready": the page sends it nothing before.

#[cfg(target_arch = "wasm32")]
fn main() {
    use std::cell::RefCell;

    use opspace::workspace::task::MapWorker;
    use wasm_bindgen::prelude::*;
    use wasm_bindgen::JsCast;

    let scope: web_sys::DedicatedWorkerGlobalScope = js_sys::global().unchecked_into();
    let worker = RefCell::new(MapWorker::default());
    let reply_to = scope.clone();
    let on_message =
        Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |e: web_sys::MessageEvent| {
            let request = e.data().as_string().unwrap_or_default();
            let reply = worker.borrow_mut().answer(&request);
            let bytes = js_sys::Uint8Array::from(reply.as_slice());
            let buffer = bytes.buffer();
            if let Err(e) =
                reply_to.post_message_with_transfer(&buffer, &js_sys::Array::of1(&buffer))
            {
                web_sys::console::error_1(&e);
            }
        });
    scope.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
    on_message.forget();
    // A message that came before this handler found none: the page holds its tasks until
    // it hears this.
    if let Err(e) = scope.post_message(&JsValue::from_str("ready")) {
        web_sys::console::error_1(&e);
    }
}

/// Natively the explorer's map workers are threads (the app's `workers` module): this
/// program is only for the browser.
#[cfg(not(target_arch = "wasm32"))]
fn main() {
    eprintln!("opspace-worker runs in a browser, as the explorer's Web Worker");
    std::process::exit(2);
}
