//! The one clock of the core: milliseconds from an arbitrary origin, monotonic, sub-millisecond
//! where the host allows it (WASM: the global `performance.now()` of the worker or of Node,
//! looked up once; native: `Instant`). Every `ms` in a report comes from here.

/// Milliseconds since an arbitrary origin.
pub fn now_ms() -> f64 {
    #[cfg(target_arch = "wasm32")]
    {
        use wasm_bindgen::JsCast;
        thread_local! {
            static NOW: Option<(js_sys::Function, wasm_bindgen::JsValue)> = {
                let perf = js_sys::Reflect::get(&js_sys::global(), &"performance".into()).ok();
                perf.and_then(|p| {
                    let f = js_sys::Reflect::get(&p, &"now".into()).ok()?.dyn_into::<js_sys::Function>().ok()?;
                    Some((f, p))
                })
            };
        }
        NOW.with(|now| {
            now.as_ref().and_then(|(f, p)| f.call0(p).ok()).and_then(|v| v.as_f64()).unwrap_or_else(js_sys::Date::now)
        })
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        use std::sync::OnceLock;
        use std::time::Instant;
        static START: OnceLock<Instant> = OnceLock::new();
        START.get_or_init(Instant::now).elapsed().as_secs_f64() * 1e3
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn never_goes_back() {
        let a = super::now_ms();
        let b = super::now_ms();
        assert!(b >= a && a >= 0.0);
    }
}
