//! The robot's meshes through a paint callback on eframe's glow renderer, with the depth
//! buffer: the other way to draw them than the CPU's painter's order (`space_view`'s
//! default), kept so that the two can be measured against each other (the 3-D view's
//! "depth buffer (GPU)" toggle; `OPSPACE_GL_MESHES=1` turns it on at start, for the smoke
//! test). The triangles arrive already projected (normalised device coordinates) and lit,
//! so the shaders only pass them through.
//!
//! glow's calls are `unsafe` (raw OpenGL): this is the one module of the workspace that
//! allows it, each block on the context eframe hands its paint callback.
#![allow(unsafe_code)]

use std::sync::{Arc, Mutex};

use eframe::egui_glow;
use egui_glow::glow::{self, HasContext as _};

/// Floats per vertex: x, y, z (normalised device coordinates), then r, g, b (0 to 1,
/// gamma-encoded as egui's colours are).
pub const FLOATS: usize = 6;

/// The program and buffers, made on the first frame that draws with them.
#[derive(Debug)]
pub struct GlMeshes {
    program: glow::Program,
    vao: glow::VertexArray,
    vbo: glow::Buffer,
}

/// What the view keeps between frames: the renderer once made, or why it could not be.
pub type Store = Arc<Mutex<Option<Result<GlMeshes, String>>>>;

impl GlMeshes {
    fn new(gl: &glow::Context) -> Result<Self, String> {
        let version = egui_glow::ShaderVersion::get(gl);
        let decl = version.version_declaration();
        let (attribute, varying_out, varying_in) = if version.is_new_shader_interface() {
            ("in", "out", "in")
        } else {
            ("attribute", "varying", "varying")
        };
        let precision = if version.is_embedded() {
            "precision mediump float;\n"
        } else {
            ""
        };
        let (out_decl, out_name) = if version.is_new_shader_interface() {
            ("out vec4 out_colour;\n", "out_colour")
        } else {
            ("", "gl_FragColor")
        };
        let vertex = format!(
            "{decl}{attribute} vec3 a_pos;\n{attribute} vec3 a_colour;\n{varying_out} vec3 v_colour;\n\
             void main() {{ v_colour = a_colour; gl_Position = vec4(a_pos, 1.0); }}\n"
        );
        let fragment = format!(
            "{decl}{precision}{varying_in} vec3 v_colour;\n{out_decl}\
             void main() {{ {out_name} = vec4(v_colour, 1.0); }}\n"
        );
        // SAFETY: glow's calls on the context eframe hands the callback, on its thread.
        unsafe {
            let program = gl.create_program()?;
            let mut shaders = Vec::new();
            for (kind, source) in [
                (glow::VERTEX_SHADER, vertex),
                (glow::FRAGMENT_SHADER, fragment),
            ] {
                let shader = gl.create_shader(kind)?;
                gl.shader_source(shader, &source);
                gl.compile_shader(shader);
                if !gl.get_shader_compile_status(shader) {
                    return Err(format!("mesh shader: {}", gl.get_shader_info_log(shader)));
                }
                gl.attach_shader(program, shader);
                shaders.push(shader);
            }
            gl.bind_attrib_location(program, 0, "a_pos");
            gl.bind_attrib_location(program, 1, "a_colour");
            gl.link_program(program);
            if !gl.get_program_link_status(program) {
                return Err(format!(
                    "mesh program: {}",
                    gl.get_program_info_log(program)
                ));
            }
            for s in shaders {
                gl.detach_shader(program, s);
                gl.delete_shader(s);
            }
            Ok(Self {
                program,
                vao: gl.create_vertex_array()?,
                vbo: gl.create_buffer()?,
            })
        }
    }

    /// Draws `vertices` ([`FLOATS`] each, three a triangle) with the depth test, in the
    /// viewport and scissor eframe set for the callback.
    fn paint(&self, gl: &glow::Context, vertices: &[f32]) {
        let bytes: Vec<u8> = vertices.iter().flat_map(|v| v.to_ne_bytes()).collect();
        let stride = (FLOATS * std::mem::size_of::<f32>()) as i32;
        // SAFETY: as in `new`; the buffer holds `vertices` whole, read as laid out above.
        unsafe {
            gl.use_program(Some(self.program));
            gl.bind_vertex_array(Some(self.vao));
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(self.vbo));
            gl.buffer_data_u8_slice(glow::ARRAY_BUFFER, &bytes, glow::STREAM_DRAW);
            gl.enable_vertex_attrib_array(0);
            gl.vertex_attrib_pointer_f32(0, 3, glow::FLOAT, false, stride, 0);
            gl.enable_vertex_attrib_array(1);
            gl.vertex_attrib_pointer_f32(1, 3, glow::FLOAT, false, stride, 12);
            gl.enable(glow::DEPTH_TEST);
            gl.depth_func(glow::LESS);
            gl.depth_mask(true);
            gl.clear_depth_f32(1.0);
            // Within the scissor eframe set to the view: the rest of the frame is egui's.
            gl.clear(glow::DEPTH_BUFFER_BIT);
            gl.draw_arrays(glow::TRIANGLES, 0, (vertices.len() / FLOATS) as i32);
            gl.disable(glow::DEPTH_TEST);
            gl.disable_vertex_attrib_array(0);
            gl.disable_vertex_attrib_array(1);
            gl.bind_vertex_array(None);
        }
    }
}

/// The paint callback that draws `vertices` in `rect` with the renderer in `store`
/// (made there on its first use; a renderer that could not be made is said once in the
/// log and draws nothing).
#[must_use]
pub fn callback(rect: egui::Rect, store: Store, vertices: Vec<f32>) -> egui::PaintCallback {
    egui::PaintCallback {
        rect,
        callback: Arc::new(egui_glow::CallbackFn::new(move |_info, painter| {
            let Ok(mut slot) = store.lock() else {
                return;
            };
            let made = slot.get_or_insert_with(|| {
                let made = GlMeshes::new(painter.gl());
                if let Err(e) = &made {
                    log::error!("the GPU mesh renderer could not be made: {e}");
                }
                made
            });
            if let Ok(r) = made {
                r.paint(painter.gl(), &vertices);
            }
        })),
    }
}
