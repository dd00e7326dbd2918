//! The JavaScript boundary: converts types, nothing else. One calling convention: typed
//! arguments in ([`Arg`], the core's own option types, their TypeScript declarations generated
//! by tsify), typed reports out (the core's result structs, serialized once by [`to_js`] or by
//! their own `IntoWasmAbi`), bulk data as typed arrays copied out of WASM memory (a later
//! allocation may grow and move it). Every failure leaves through one conversion
//! ([`CoreError`]): a JS `Error` whose `code` is the core's [`ErrorCode`] and whose `line` is the
//! input line where there is one.
//!
//! One file per feature, each adding methods to the one `Workspace` class.

mod bounds;
mod check;
mod collide;
mod formats;
mod scene;
mod simplify;

use crate::error::{Error, ErrorCode};
use crate::progress::ProgressStage;
use crate::workspace::Workspace as CoreWorkspace;
use js_sys::Function;
use serde::de::DeserializeOwned;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use tsify_next::Tsify;
use wasm_bindgen::convert::{FromWasmAbi, OptionFromWasmAbi};
use wasm_bindgen::describe::WasmDescribe;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TS: &'static str = r#"
/** A model's id: the core's, the worker's and the page's alike (never reused). */
export type MeshId = number;
"#;

// The threaded build's `initThreadPool(n)`: starts n Web Workers on this instance's memory and
// makes them rayon's pool (`par`); the worker awaits it before the first call.
#[cfg(all(feature = "threads", target_arch = "wasm32"))]
pub use wasm_bindgen_rayon::init_thread_pool;

/// After `initThreadPool` resolved: the core's parallel work may use the pool from now on.
#[cfg(all(feature = "threads", target_arch = "wasm32"))]
#[wasm_bindgen(js_name = threadPoolStarted)]
pub fn thread_pool_started() {
    crate::par::pool_started();
}

static LAST_PANIC: Mutex<Option<String>> = Mutex::new(None);
static PANIC_LOGGING: AtomicBool = AtomicBool::new(true);
/// The page's `BroadcastChannel` for panics of pool workers (`setPanicChannel`).
static PANIC_CHANNEL: Mutex<Option<String>> = Mutex::new(None);

#[wasm_bindgen]
extern "C" {
    type BroadcastChannel;
    #[wasm_bindgen(constructor, catch)]
    fn new(name: &str) -> Result<BroadcastChannel, JsValue>;
    #[wasm_bindgen(method, js_name = postMessage, catch)]
    fn post_message(this: &BroadcastChannel, message: &JsValue) -> Result<(), JsValue>;
    #[wasm_bindgen(method)]
    fn close(this: &BroadcastChannel);
}

/// A panic in a pool worker traps that worker only, while the thread that called into the
/// core waits in a join for work that never comes, so the worker never answers. Posted before
/// the trap, the message reaches the page at once, and the page replaces the worker and its pool.
fn tell_the_page(message: &str) {
    let Some(name) = PANIC_CHANNEL.lock().ok().and_then(|c| c.clone()) else { return };
    if let Ok(channel) = BroadcastChannel::new(&name) {
        let _ = channel.post_message(&message.into());
        channel.close();
    }
}

#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        if PANIC_LOGGING.load(Ordering::Relaxed) {
            console_error_panic_hook::hook(info);
        }
        let message = info.to_string().replace('\n', " ");
        if crate::par::in_pool() {
            tell_the_page(&message);
        }
        if let Ok(mut last) = LAST_PANIC.lock() {
            *last = Some(message);
        }
    }));
    // Gets the tree build and pair query compiled optimised before their first real use.
    crate::collide::warm_up();
}

/// The message of the last panic (a panic aborts into a `RuntimeError: unreachable` that
/// carries no text). Reading it clears it.
#[wasm_bindgen(js_name = takePanicMessage)]
pub fn take_panic_message() -> Option<String> {
    LAST_PANIC.lock().ok().and_then(|mut last| last.take())
}

/// The CLI turns console logging of panics off: it reports one line itself.
#[wasm_bindgen(js_name = setPanicLogging)]
pub fn set_panic_logging(on: bool) {
    PANIC_LOGGING.store(on, Ordering::Relaxed);
}

/// Panics on purpose, so the tests can prove a panic surfaces as a JS error and that the worker
/// recovers from it.
#[wasm_bindgen(js_name = debugPanic)]
pub fn debug_panic(message: &str) {
    panic!("debugPanic: {message}");
}

/// Where a pool worker's panic is posted (a `BroadcastChannel` name the page listens on).
#[wasm_bindgen(js_name = setPanicChannel)]
pub fn set_panic_channel(name: &str) {
    if let Ok(mut channel) = PANIC_CHANNEL.lock() {
        *channel = Some(name.to_owned());
    }
}

/// [`debug_panic`] inside a parallel section: on a pool worker in the threaded build (in
/// order on this thread in the plain one), so the tests can prove that panic is reported too.
#[wasm_bindgen(js_name = debugPanicParallel)]
pub fn debug_panic_parallel(message: &str) {
    crate::par::map(vec![false, true], |boom| {
        if boom {
            panic!("debugPanic: {message}");
        }
    });
}

/// Every default and limit of the core (`schema::DEFAULTS`).
#[wasm_bindgen]
pub fn defaults() -> crate::schema::Defaults {
    crate::schema::DEFAULTS
}

/// What the cached trees of every mesh hold (bytes, count, budget, evictions).
#[wasm_bindgen(js_name = cacheUsage)]
pub fn cache_usage() -> crate::cache::CacheUsage {
    crate::cache::usage()
}

/// A failure of the core as JavaScript sees it: an `Error` with `code` (and `line`).
pub struct CoreError(Error);

impl From<Error> for CoreError {
    fn from(e: Error) -> Self {
        CoreError(e)
    }
}

impl From<CoreError> for JsValue {
    fn from(e: CoreError) -> JsValue {
        let err = js_sys::Error::new(&e.0.to_string());
        let code: ErrorCode = e.0.code();
        // Setting a property on a fresh Error cannot fail.
        let _ = js_sys::Reflect::set(&err, &"code".into(), &code.as_str().into());
        if let Some(line) = e.0.line() {
            let _ = js_sys::Reflect::set(&err, &"line".into(), &JsValue::from_f64(line as f64));
        }
        err.into()
    }
}

pub(crate) type JsResult<T> = Result<T, CoreError>;

/// A typed argument: `T`'s TypeScript type on the way in, serde on arrival. A value that does
/// not fit `T` becomes an `invalid-argument` error returned by the call ([`Arg::get`]), not a
/// throw from inside the conversion.
pub struct Arg<T>(crate::Result<T>);

impl<T> Arg<T> {
    pub fn get(self) -> crate::Result<T> {
        self.0
    }
}

impl<T: Tsify> WasmDescribe for Arg<T>
where
    T::JsType: WasmDescribe,
{
    fn describe() {
        <T::JsType as WasmDescribe>::describe()
    }
}

impl<T: Tsify + DeserializeOwned> FromWasmAbi for Arg<T>
where
    T::JsType: FromWasmAbi,
{
    type Abi = <T::JsType as FromWasmAbi>::Abi;

    unsafe fn from_abi(js: Self::Abi) -> Self {
        let value: JsValue = T::JsType::from_abi(js).into();
        Arg(serde_wasm_bindgen::from_value(value).map_err(|e| {
            let name = std::any::type_name::<T>().rsplit("::").next().unwrap_or("argument");
            Error::InvalidArgument(format!("{name}: {e}"))
        }))
    }
}

impl<T: Tsify + DeserializeOwned> OptionFromWasmAbi for Arg<T>
where
    T::JsType: OptionFromWasmAbi,
{
    fn is_none(abi: &Self::Abi) -> bool {
        <T::JsType as OptionFromWasmAbi>::is_none(abi)
    }
}

/// An optional typed argument: absent (`undefined` or `null`) is `T::default()`.
pub(crate) fn or_default<T: Default>(arg: Option<Arg<T>>) -> crate::Result<T> {
    arg.map_or_else(|| Ok(T::default()), Arg::get)
}

/// The one serialization of a report, with the settings its own type declares.
pub(crate) fn to_js<T: Tsify + serde::Serialize>(value: &T) -> JsResult<JsValue> {
    value.into_js().map(Into::into).map_err(|e| Error::Internal(format!("a report did not serialize: {e}")).into())
}

#[wasm_bindgen(js_name = Workspace)]
pub struct Workspace {
    inner: CoreWorkspace,
}

impl Default for Workspace {
    fn default() -> Self {
        Self::new()
    }
}

#[wasm_bindgen(js_class = Workspace)]
impl Workspace {
    #[wasm_bindgen(constructor)]
    pub fn new() -> Workspace {
        Workspace { inner: CoreWorkspace::new() }
    }

    /// Spins for `ms` milliseconds reporting progress, so tests can cancel a running call; the
    /// first `silent_ms` of it report nothing (a call that goes quiet, for the timeout tests).
    #[wasm_bindgen(js_name = debugBusy)]
    pub fn debug_busy(&self, ms: f64, silent_ms: Option<f64>, progress: Option<Function>) -> JsResult<()> {
        with_progress(progress, |p| {
            let start = crate::clock::now_ms();
            let quiet = silent_ms.unwrap_or(0.0);
            loop {
                let elapsed = crate::clock::now_ms() - start;
                if elapsed >= ms {
                    return Ok(());
                }
                if elapsed >= quiet {
                    p.report(ProgressStage::Busy, elapsed / ms)?;
                }
            }
        })
    }
}

/// Runs `f` with a core `Progress` that calls the JS callback. A throwing callback must not
/// abort the work; only a `false` return cancels.
pub(crate) fn with_progress<T>(
    callback: Option<Function>,
    f: impl FnOnce(&mut crate::progress::Progress) -> crate::Result<T>,
) -> JsResult<T> {
    let mut report = |stage: ProgressStage, fraction: f64| match &callback {
        Some(cb) => cb
            .call2(&JsValue::NULL, &JsValue::from_str(stage.label()), &JsValue::from_f64(fraction))
            .map_or(true, |v| v != JsValue::FALSE),
        None => true,
    };
    Ok(f(&mut crate::progress::Progress::new(&mut report))?)
}
