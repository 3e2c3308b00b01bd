//! The 3-D view of a spatial arm: an orbit camera (drag to turn, scroll to zoom,
//! double-click to reset), the arm drawn from its frames (links between joint origins,
//! joint axes, the tool frame, the floor grid and the base), and at the tool D_a0 and D_av
//! as translucent shaded zonotopes with their edges, depth-sorted so that they read from
//! any side, the inscribed spheres (outline and touching direction) and the
//! gravity-biased set as an outline.

use egui::{Color32, Mesh, Pos2, Rect, Sense, Shape, Stroke};
use glam::{DMat4, DVec3, DVec4};

use opspace::Figure;

use crate::panels::export::{slug, Export, ARM_VIEW_ITEMS};

use crate::meshes::RobotMeshes;
use crate::panels::capability::SpatialSlice;
use crate::panels::summary::CloudPoint;
use crate::session::{Edit, Session};
use opspace::dynamics::chain::Kinematics;

/// An orbit camera about `target`, z up: yaw about z, pitch above the floor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Turn about the vertical (rad).
    pub yaw: f64,
    /// Elevation above the floor (rad, within ±85°).
    pub pitch: f64,
    /// Distance from the target (m).
    pub distance: f64,
    /// The point looked at (m, root frame).
    pub target: DVec3,
}

const PITCH_LIMIT: f64 = 85.0 * std::f64::consts::PI / 180.0;
const FIELD_OF_VIEW: f64 = 40.0 * std::f64::consts::PI / 180.0;
/// The tool handle's radius (points): a drag that starts within it moves the tool.
const TOOL_HANDLE: f32 = 12.0;

impl Camera {
    /// The view that frames an arm of reach `reach` (m) standing on the origin.
    #[must_use]
    pub fn framing(reach: f64) -> Self {
        let reach = if reach.is_finite() && reach > 0.0 {
            reach
        } else {
            1.0
        };
        Self {
            yaw: 0.9,
            pitch: 0.45,
            distance: 2.2 * reach,
            target: DVec3::new(0.0, 0.0, 0.3 * reach),
        }
    }

    /// The view from the default direction that frames `points` (m) and a ball of
    /// `ball` m about `tool` (where the polytopes are drawn) in a view of `aspect`
    /// (width / height): looking at the middle of their box, from the nearest distance at
    /// which every point (and the ball's box) projects inside the view, with a margin of a
    /// tenth.
    #[must_use]
    pub fn frame(points: &[DVec3], tool: DVec3, ball: f64, aspect: f64) -> Self {
        let mut view = Self::framing(1.0);
        let mut all = points.to_vec();
        all.extend(crate::meshes::box_corners(
            tool - DVec3::splat(ball),
            tool + DVec3::splat(ball),
        ));
        let (lo, hi) = all.iter().fold(
            (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        let centre = 0.5 * (lo + hi);
        if !centre.is_finite() {
            return view;
        }
        view.target = centre;
        let toward_eye = (view.eye() - centre).normalize_or_zero();
        let right = (-toward_eye).cross(DVec3::Z).normalize_or_zero();
        let up = right.cross(-toward_eye);
        let tan_v = (0.5 * FIELD_OF_VIEW).tan();
        let tan_h = if aspect.is_finite() && aspect > 0.0 {
            aspect * tan_v
        } else {
            tan_v
        };
        let distance = all
            .iter()
            .map(|p| {
                let v = *p - centre;
                let lateral = (v.dot(right).abs() / tan_h).max(v.dot(up).abs() / tan_v);
                v.dot(toward_eye) + 1.1 * lateral
            })
            .fold(0.0, f64::max);
        if distance.is_finite() && distance > 0.0 {
            view.distance = distance;
        }
        view
    }

    /// The eye's position (m).
    #[must_use]
    pub fn eye(&self) -> DVec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * DVec3::new(cp * cy, cp * sy, sp)
    }

    /// Turns the camera by a pointer drag of `dx`, `dy` points.
    pub fn orbit(&mut self, dx: f64, dy: f64) {
        self.yaw -= 0.01 * dx;
        self.pitch = (self.pitch + 0.01 * dy).clamp(-PITCH_LIMIT, PITCH_LIMIT);
    }

    /// Zooms by a scroll of `dy` points (up is closer).
    pub fn zoom(&mut self, dy: f64, reach: f64) {
        let factor = (-0.002 * dy).exp();
        self.distance = (self.distance * factor).clamp(0.2 * reach, 20.0 * reach);
    }

    fn projector(&self, rect: Rect) -> Projector {
        let aspect = f64::from(rect.width() / rect.height().max(1.0));
        let view = DMat4::look_at_rh(self.eye(), self.target, DVec3::Z);
        let near = 0.01 * self.distance;
        let projection =
            DMat4::perspective_rh_gl(FIELD_OF_VIEW, aspect, near, 100.0 * self.distance);
        Projector {
            view_projection: projection * view,
            rect,
            eye: self.eye(),
        }
    }
}

/// World points to screen points.
struct Projector {
    view_projection: DMat4,
    rect: Rect,
    eye: DVec3,
}

impl Projector {
    /// The screen point of `p` and its depth (distance along the view), `None` behind the
    /// eye.
    fn project(&self, p: DVec3) -> Option<(Pos2, f64)> {
        let c: DVec4 = self.view_projection * p.extend(1.0);
        if !c.is_finite() || c.w <= 1e-9 {
            return None;
        }
        let (x, y) = (c.x / c.w, c.y / c.w);
        let centre = self.rect.center();
        let pos = Pos2::new(
            centre.x + (x as f32) * 0.5 * self.rect.width(),
            centre.y - (y as f32) * 0.5 * self.rect.height(),
        );
        Some((pos, c.w))
    }

    fn point(&self, p: DVec3) -> Option<Pos2> {
        self.project(p).map(|(q, _)| q)
    }

    fn segment(&self, shapes: &mut Vec<Shape>, a: DVec3, b: DVec3, stroke: Stroke) {
        if let (Some(a), Some(b)) = (self.point(a), self.point(b)) {
            shapes.push(Shape::line_segment([a, b], stroke));
        }
    }
}

/// What the 3-D view drew of the pinned reference.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct ReferenceDrawn {
    /// Where its tool was drawn (points).
    pub tool: [f32; 2],
    /// The segments of its ghost arm (base, joints, tool).
    pub links: usize,
    /// The edges of its D_a0 outline, on the design's acceleration scale.
    pub polytope_edges: usize,
}

/// D_a0's fill, D_av's, and the gravity-biased set's outline.
const ZERO_COLOUR: Color32 = Color32::from_rgb(70, 130, 220);
const MAX_SPEED_COLOUR: Color32 = Color32::from_rgb(235, 140, 40);
const GRAVITY_COLOUR: Color32 = Color32::from_rgb(60, 170, 90);
const FORCE_COLOUR: Color32 = Color32::from_rgb(170, 90, 220);
/// The arm's links.
pub const ARM_COLOUR: Color32 = Color32::from_gray(150);
/// The pinned reference: its ghost arm and its D_a0 outline.
const REFERENCE_COLOUR: Color32 = Color32::from_rgb(240, 120, 190);

/// What the 3-D view draws besides the arm and its polytopes, when given: the workspace
/// summary's samples (tool positions coloured by a figure) and the capability map's slice.
#[derive(Clone, Copy, Default)]
pub struct Overlays<'a> {
    /// The samples and the figure that colours them.
    pub cloud: Option<(&'a [CloudPoint], Figure)>,
    /// The capability map's slice.
    pub slice: Option<&'a SpatialSlice>,
}

/// The 3-D view: its camera, and the acceleration scale (metres of the drawing per m/s²),
/// fixed per design so that polytopes compare across configurations.
#[derive(Debug, Clone, Default)]
pub struct SpaceView {
    camera: Option<Camera>,
    /// ((design revision, reference revision), scale).
    scale: Option<((u64, u64), f64)>,
    /// While the tool is dragged: where the pointer wants it (m, root frame).
    tool_target: Option<DVec3>,
    /// Where the tool was drawn (points), for the tests.
    pub tool_on_screen: Option<Pos2>,
    /// The view's rectangle and the box of what the last frame drew of the arm and its
    /// polytopes (points), for the tests.
    pub drawn_bounds: Option<[Rect; 2]>,
    /// What the last frame drew of the pinned reference, for the tests.
    pub reference_drawn: Option<ReferenceDrawn>,
    /// Draw Yoshikawa's manipulability ellipsoids of E0 and Ev (their principal ellipses).
    pub show_ellipsoids: bool,
    /// Draw the force polytope (eq. 16) at the tool, on its own scale.
    pub show_force: bool,
    /// (design revision, metres of the drawing per newton).
    force_scale: Option<(u64, f64)>,
    /// The arm's meshes, read once per arm (its id).
    meshes: Option<(u64, std::sync::Arc<RobotMeshes>)>,
    /// Draw the links as lines between the joints, not as the URDF's meshes.
    pub links_as_lines: bool,
    /// Draw the meshes through the GPU's depth buffer ([`crate::gl_meshes`]) instead of
    /// sorted on the CPU.
    pub depth_buffer: bool,
    /// The GPU renderer of the meshes, once made.
    gl_meshes: crate::gl_meshes::Store,
    /// How many mesh triangles the last frame drew (after back faces were dropped).
    pub mesh_triangles: usize,
    /// The Export menu: the arm view and the polytopes, from the camera's direction.
    pub export: Export,
    /// How far a Shift-drag moved the capability slice's plane this frame (m, along its
    /// axis), for the app to hand to the capability panel.
    pub slice_moved: Option<f64>,
}

impl SpaceView {
    /// The camera (after the first frame).
    #[must_use]
    pub fn camera(&self) -> Option<Camera> {
        self.camera
    }

    /// Forgets the camera and the scale (a new robot); keeps the renderer chosen for the
    /// meshes, and the renderer itself.
    pub fn reset(&mut self) {
        *self = Self {
            depth_buffer: self.depth_buffer,
            gl_meshes: self.gl_meshes.clone(),
            ..Self::default()
        };
    }

    /// Draws the view, with the overlays `more`; returns the configuration that puts the tool
    /// where the user dragged it (damped least squares from the core). A drag that starts on
    /// the tool moves it in the plane facing the camera; any other drag turns the camera.
    pub fn ui(&mut self, ui: &mut egui::Ui, session: &Session, more: Overlays<'_>) -> Option<Edit> {
        let Overlays { cloud, slice } = more;
        let mut edit = None;
        let k = session.placed().kinematics();
        let n = k.dof;
        let reach = reach_of(session);
        let width = ui.available_width().max(200.0);
        let size = egui::vec2(width, (0.75 * width).clamp(240.0, 620.0));
        let (rect, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
        let tool = k.tool_in_base;
        // The arm as it stands, and the polytopes' ball at the tool (a fifth of the
        // reach): what a new robot's first view, and a double-click, frame. Edits and an
        // optimizer's Apply keep the camera; another arm starts a new view.
        let mut arm_points: Vec<DVec3> = vec![DVec3::ZERO];
        arm_points.extend(k.joint_origins[..n].iter().copied());
        arm_points.push(tool);
        let aspect = f64::from(rect.width() / rect.height().max(1.0));
        let meshes = self.meshes_of(session);
        // The meshes' boxes too, when they are drawn; worked out only when a view is framed.
        let framed = || {
            let mut points = arm_points.clone();
            if let Some(m) = meshes.as_ref().filter(|_| !self.links_as_lines) {
                points.extend(m.corners(k));
            }
            Camera::frame(&points, tool, 0.2 * reach, aspect)
        };
        let mut camera = self.camera.unwrap_or_else(framed);
        if response.drag_started() {
            let on_tool = response.interact_pointer_pos().is_some_and(|p| {
                camera
                    .projector(rect)
                    .point(tool)
                    .is_some_and(|t| (t - p).length() <= TOOL_HANDLE)
            });
            self.tool_target = on_tool.then_some(tool);
        }
        if !response.dragged() {
            self.tool_target = None;
        }
        if response.double_clicked() {
            camera = framed();
        } else if let (Some(target), true) = (self.tool_target, response.dragged()) {
            let d = response.drag_delta();
            let forward = (camera.target - camera.eye()).normalize_or_zero();
            let right = forward.cross(DVec3::Z).normalize_or_zero();
            let up = right.cross(forward);
            let depth = (tool - camera.eye()).dot(forward).max(1e-6);
            let per_point = 2.0 * depth * (0.5 * FIELD_OF_VIEW).tan() / f64::from(rect.height());
            let moved = target + per_point * (f64::from(d.x) * right - f64::from(d.y) * up);
            self.tool_target = Some(moved);
            if d != egui::Vec2::ZERO {
                if let Some(r) =
                    opspace::dynamics::ik::reach_position(session.chain(), session.q(), moved)
                {
                    edit = Some(Edit::SetQ(r.q));
                }
            }
        } else if let (Some(slice), true, true) =
            (slice, response.dragged(), ui.input(|i| i.modifiers.shift))
        {
            // Shift-drag: the slice's plane follows the pointer along its axis (the drag
            // projected on the axis as drawn).
            let proj = camera.projector(rect);
            let mut centre = DVec3::ZERO;
            centre[slice.axis] = slice.at;
            let mut ahead = centre;
            ahead[slice.axis] += 0.1;
            if let (Some(a), Some(b)) = (proj.point(centre), proj.point(ahead)) {
                let along = b - a;
                if along.length_sq() > 1.0 {
                    let d = response.drag_delta();
                    self.slice_moved = Some(0.1 * f64::from(d.dot(along) / along.length_sq()));
                }
            }
        } else if response.dragged() {
            let d = response.drag_delta();
            camera.orbit(f64::from(d.x), f64::from(d.y));
        }
        if response.hovered() {
            // Taken, not only read: the scroll zooms the view and does not also scroll the
            // panel the view sits in.
            let scroll = ui.input_mut(|i| std::mem::take(&mut i.smooth_scroll_delta).y);
            // egui's scroll is positive for a wheel turned up (away): closer, as in every
            // map and 3-D viewer.
            if scroll != 0.0 {
                camera.zoom(f64::from(scroll), reach);
            }
        }
        self.camera = Some(camera);
        let proj = camera.projector(rect);
        let painter = ui.painter_at(rect);
        let mut shapes = Vec::new();
        let visuals = ui.visuals().clone();
        let visuals = &visuals;
        // A frame, not a fill: a software rasteriser pays for every filled pixel.
        shapes.push(Shape::rect_stroke(
            rect,
            0.0,
            Stroke::new(1.0, visuals.weak_text_color()),
            egui::StrokeKind::Inside,
        ));
        // The floor grid, 10 cells across the reach each way, and the base.
        let grid = Stroke::new(1.0, visuals.weak_text_color().gamma_multiply(0.35));
        let half = reach.max(0.1);
        for i in -10..=10 {
            let t = half * f64::from(i) / 10.0;
            proj.segment(
                &mut shapes,
                DVec3::new(t, -half, 0.0),
                DVec3::new(t, half, 0.0),
                grid,
            );
            proj.segment(
                &mut shapes,
                DVec3::new(-half, t, 0.0),
                DVec3::new(half, t, 0.0),
                grid,
            );
        }
        let base = 0.08 * reach;
        for (a, b) in [
            (DVec3::new(-base, -base, 0.0), DVec3::new(base, -base, 0.0)),
            (DVec3::new(base, -base, 0.0), DVec3::new(base, base, 0.0)),
            (DVec3::new(base, base, 0.0), DVec3::new(-base, base, 0.0)),
            (DVec3::new(-base, base, 0.0), DVec3::new(-base, -base, 0.0)),
        ] {
            proj.segment(&mut shapes, a, b, Stroke::new(2.0, visuals.text_color()));
        }
        // The capability slice on the floor's lines; the arm is drawn last, over the slice,
        // the samples and the translucent polytopes, which never hide it.
        if let Some(slice) = slice {
            painter.extend(std::mem::take(&mut shapes));
            slice_ui(&painter, &proj, rect, slice, visuals);
        }
        painter.extend(std::mem::take(&mut shapes));
        // The links: the URDF's meshes, shaded and depth-sorted, or lines between the
        // joint origins; then the joint axes and the tool frame over them.
        self.mesh_triangles = 0;
        let mut mesh_bounds = Rect::NOTHING;
        if let Some(m) = meshes
            .as_ref()
            .filter(|m| !self.links_as_lines && m.triangles() > 0)
        {
            if self.depth_buffer {
                let (vertices, bounds, drawn) = mesh_vertices(m, k, &proj);
                self.mesh_triangles = drawn;
                mesh_bounds = bounds;
                painter.add(crate::gl_meshes::callback(
                    rect,
                    self.gl_meshes.clone(),
                    vertices,
                ));
            } else {
                let (mesh, drawn) = mesh_shape(m, k, &proj);
                self.mesh_triangles = drawn;
                for v in &mesh.vertices {
                    mesh_bounds.extend_with(v.pos);
                }
                painter.add(Shape::mesh(mesh));
            }
            // A body without geometry (its mesh missing, or none given) keeps its line:
            // segment j runs along body j (the base to joint 1, joint j to joint j + 1,
            // the last joint to the tool).
            let link = Stroke::new(5.0, ARM_COLOUR);
            for (j, w) in arm_points.windows(2).enumerate() {
                if m.bodies.get(j).is_none_or(Vec::is_empty) {
                    proj.segment(&mut shapes, w[0], w[1], link);
                }
            }
        } else {
            let link = Stroke::new(5.0, ARM_COLOUR);
            for w in arm_points.windows(2) {
                proj.segment(&mut shapes, w[0], w[1], link);
            }
        }
        // The pinned reference: a dashed ghost of its arm.
        let ghost = Stroke::new(2.0, REFERENCE_COLOUR);
        let mut reference_drawn = None;
        if let Some(r) = session.reference() {
            let rk = r.placed().kinematics();
            let mut ghost_points = vec![DVec3::ZERO];
            ghost_points.extend(rk.joint_origins[..rk.dof].iter().copied());
            ghost_points.push(rk.tool_in_base);
            let screen: Option<Vec<Pos2>> = ghost_points.iter().map(|p| proj.point(*p)).collect();
            if let (Some(screen), Some(tool)) = (screen, proj.point(rk.tool_in_base)) {
                shapes.extend(Shape::dashed_line(&screen, ghost, 6.0, 4.0));
                reference_drawn = Some(ReferenceDrawn {
                    tool: [tool.x, tool.y],
                    links: screen.len() - 1,
                    polytope_edges: 0,
                });
            }
        }
        self.reference_drawn = reference_drawn;
        let axis_len = 0.07 * reach;
        for i in 0..n {
            let s = k.axes[i];
            let dir = if s.angular.length_squared() > 0.0 {
                s.angular
            } else {
                s.linear
            };
            let o = k.joint_origins[i];
            proj.segment(
                &mut shapes,
                o - axis_len * dir,
                o + axis_len * dir,
                Stroke::new(3.0, Color32::from_rgb(220, 190, 40)),
            );
            if let Some(p) = proj.point(o) {
                shapes.push(Shape::circle_filled(p, 3.5, visuals.text_color()));
            }
        }
        self.tool_on_screen = proj.point(tool);
        if let Some(p) = self.tool_on_screen {
            // The handle: a drag from here moves the tool.
            shapes.push(Shape::circle_stroke(
                p,
                TOOL_HANDLE,
                Stroke::new(1.5, visuals.strong_text_color()),
            ));
        }
        for (c, colour) in [
            (k.tool_rotation.x_axis, Color32::from_rgb(220, 60, 60)),
            (k.tool_rotation.y_axis, Color32::from_rgb(60, 180, 60)),
            (k.tool_rotation.z_axis, Color32::from_rgb(60, 90, 230)),
        ] {
            proj.segment(
                &mut shapes,
                tool,
                tool + 0.06 * reach * c,
                Stroke::new(2.0, colour),
            );
        }
        let arm = shapes;
        if let Some((points, figure)) = cloud {
            // While the pointer is held (a drag) every fourth sample: the frame first.
            let stride = if ui.input(|i| i.pointer.any_down()) {
                4
            } else {
                1
            };
            cloud_ui(&painter, &proj, rect, points, figure, visuals, stride);
        }
        let Some(a) = session.placed().analysis() else {
            painter.extend(arm);
            let why = session
                .placed()
                .analysis_error()
                .map_or_else(|| "no analysis".to_owned(), ToString::to_string);
            painter.text(
                rect.left_top() + egui::vec2(8.0, 8.0),
                egui::Align2::LEFT_TOP,
                format!("no polytopes here: {why}"),
                egui::FontId::proportional(13.0),
                visuals.error_fg_color,
            );
            return edit;
        };
        let drawn = session.placed().drawn();
        // One acceleration scale per design and reference: the farthest corner of their
        // D_a0 at a fifth of the reach where the pair was first drawn.
        let scale_key = (session.revision(), session.reference_revision());
        let scale = match self.scale {
            Some((key, s)) if key == scale_key => s,
            _ => {
                let reference = session.reference().map(|r| &r.placed().drawn().zero);
                let far = drawn
                    .zero
                    .iter()
                    .chain(reference.into_iter().flatten())
                    .flatten()
                    .map(|p| DVec3::from_array(*p).length())
                    .fold(0.0, f64::max);
                let s = if far > 0.0 && far.is_finite() {
                    0.2 * reach / far
                } else {
                    1e-3
                };
                self.scale = Some((scale_key, s));
                s
            }
        };
        if let Some(r) = session.reference() {
            // The reference's D_a0 as a thin outline at its own tool, on the same scale.
            let rtool = r.placed().kinematics().tool_in_base;
            let stroke = Stroke::new(1.0, REFERENCE_COLOUR);
            let mut count = 0;
            for f in &r.placed().drawn().zero {
                let screen: Option<Vec<Pos2>> = f
                    .iter()
                    .map(|p| proj.point(rtool + scale * DVec3::from_array(*p)))
                    .collect();
                let Some(screen) = screen else { continue };
                for i in 0..screen.len() {
                    painter.line_segment([screen[i], screen[(i + 1) % screen.len()]], stroke);
                    count += 1;
                }
            }
            if let Some(d) = self.reference_drawn.as_mut() {
                d.polytope_edges = count;
            }
        }
        let at = |p: [f64; 3]| tool + scale * DVec3::from_array(p);
        let mut faces: Vec<(f64, Vec<DVec3>, Color32, bool)> = Vec::new();
        for (set, colour, fill) in [
            (&drawn.zero, ZERO_COLOUR, true),
            (&drawn.max_speed, MAX_SPEED_COLOUR, true),
            (&drawn.gravity_biased, GRAVITY_COLOUR, false),
        ] {
            for f in set {
                let world: Vec<DVec3> = f.iter().map(|p| at(*p)).collect();
                let centroid = world.iter().copied().sum::<DVec3>() / world.len().max(1) as f64;
                let depth = (centroid - proj.eye).length();
                faces.push((depth, world, colour, fill));
            }
        }
        // Far faces first: translucent faces over each other read correctly from any side.
        faces.sort_by(|x, y| y.0.total_cmp(&x.0));
        let mut mesh = Mesh::default();
        let mut edges = Vec::new();
        for (_, world, colour, fill) in &faces {
            let Some(screen) = world
                .iter()
                .map(|p| proj.point(*p))
                .collect::<Option<Vec<Pos2>>>()
            else {
                continue;
            };
            let normal = newell(world);
            let centroid = world.iter().copied().sum::<DVec3>() / world.len() as f64;
            let toward = (proj.eye - centroid).normalize_or_zero();
            let facing = normal.dot(toward);
            if *fill {
                // Lambert shading with the light at the eye; back faces dimmer.
                let light = 0.45 + 0.55 * facing.abs();
                let alpha = if facing > 0.0 { 70 } else { 40 };
                let c = shade(*colour, light, alpha);
                let first = mesh.vertices.len() as u32;
                for p in &screen {
                    mesh.colored_vertex(*p, c);
                }
                for i in 1..screen.len().saturating_sub(1) {
                    mesh.add_triangle(first, first + i as u32, first + i as u32 + 1);
                }
            }
            let width = if facing > 0.0 { 1.2 } else { 0.6 };
            let edge = Stroke::new(width, colour.gamma_multiply(0.9));
            for i in 0..screen.len() {
                edges.push(Shape::line_segment(
                    [screen[i], screen[(i + 1) % screen.len()]],
                    edge,
                ));
            }
        }
        let mut bounds = mesh_bounds;
        for p in arm_points.iter().filter_map(|p| proj.point(*p)) {
            bounds.extend_with(p);
        }
        for v in &mesh.vertices {
            bounds.extend_with(v.pos);
        }
        self.drawn_bounds = Some([rect, bounds]);
        painter.add(Shape::mesh(mesh));
        painter.extend(edges);
        if self.show_ellipsoids {
            for (m, colour) in [
                (Some(&a.e_zero), ZERO_COLOUR),
                (a.e_max_speed.as_ref(), MAX_SPEED_COLOUR),
            ] {
                if let Some(m) = m {
                    ellipsoid_ui(&painter, &proj, m, session, tool, scale, colour);
                }
            }
        }
        let mut force_note = None;
        if self.show_force {
            let f = session.placed().measures().map(|m| &m.force);
            if let Some(f) = f.filter(|f| f.vertices.first().is_some_and(|v| v.len() == 3)) {
                let far = f
                    .vertices
                    .iter()
                    .map(|v| DVec3::new(v[0], v[1], v[2]).length())
                    .fold(0.0, f64::max);
                let s = match self.force_scale {
                    Some((rev, s)) if rev == session.revision() => s,
                    _ => {
                        let s = if far > 0.0 { 0.2 * reach / far } else { 1e-3 };
                        self.force_scale = Some((session.revision(), s));
                        s
                    }
                };
                let stroke = Stroke::new(1.5, FORCE_COLOUR);
                let at = |v: &[f64]| tool + s * DVec3::new(v[0], v[1], v[2]);
                for [i, j] in &f.edges {
                    if let (Some(p), Some(q)) = (
                        proj.point(at(&f.vertices[*i])),
                        proj.point(at(&f.vertices[*j])),
                    ) {
                        painter.line_segment([p, q], stroke);
                    }
                }
                force_note = Some(format!(
                    "; force polytope (purple, 1 kN = {:.0} mm; isotropic force {:.1} N)",
                    1e6 * s,
                    f.iso_force
                ));
            } else {
                force_note = Some("; no force polytope to draw for this task".to_owned());
            }
        }
        // The inscribed spheres: outline (the projected radius) and the touching direction.
        let right = (proj.eye - camera.target)
            .cross(DVec3::Z)
            .normalize_or_zero();
        for (ball, colour) in [
            (&a.iso_accel_zero, ZERO_COLOUR),
            (&a.iso_accel_max_speed, MAX_SPEED_COLOUR),
        ] {
            let r = ball.radius * scale;
            if r.is_nan() || r <= 0.0 {
                continue;
            }
            let (Some(c), Some(edge)) = (proj.point(tool), proj.point(tool + r * right)) else {
                continue;
            };
            let screen_r = (edge - c).length();
            painter.circle_stroke(c, screen_r, Stroke::new(1.5, colour));
            let d = &ball.direction;
            if d.len() >= 3 {
                let dir = DVec3::new(d[0], d[1], d[2]);
                if let (Some(p), true) = (proj.point(tool + r * dir), dir.is_finite()) {
                    painter.line_segment([c, p], Stroke::new(1.5, colour));
                    painter.circle_filled(p, 3.0, colour);
                }
            }
        }
        painter.extend(arm);
        let mut legend = format!(
            "D_a0 (blue), D_av (orange), gravity-biased set (green outline); 1 m/s² = {:.1} mm",
            1000.0 * scale
        );
        if let Some(r) = session.reference() {
            legend.push_str(&format!(
                "; pink, dashed: the reference {:?}, its D_a0 outlined",
                r.design().name()
            ));
        }
        if self.show_ellipsoids {
            legend.push_str("; thin rings: the manipulability ellipsoids' principal ellipses");
        }
        if let Some(note) = force_note {
            legend.push_str(&note);
        }
        if drawn.projected {
            legend.push_str("; translational part");
            ui.label(
                "The drawing shows the translational part of the 6-D polytopes (their \
                 projections onto x, y, z); r0 and rv in the metrics are the 6-D radii.",
            );
        }
        // Wrapped to the view's width: a long legend (a reference, the force polytope) is
        // read whole.
        let galley = painter.layout(
            legend,
            egui::FontId::proportional(12.0),
            visuals.text_color(),
            rect.width() - 16.0,
        );
        painter.galley(
            rect.left_top() + egui::vec2(8.0, 8.0),
            galley,
            visuals.text_color(),
        );
        match meshes.as_deref() {
            Some(m) if m.triangles() > 0 => {
                ui.horizontal(|ui| {
                    ui.checkbox(&mut self.links_as_lines, "links as lines");
                    // Native only: the browser's WebGL path is not measured or tested.
                    #[cfg(not(target_arch = "wasm32"))]
                    ui.checkbox(&mut self.depth_buffer, "depth buffer (GPU)")
                        .on_hover_text(
                            "draw the meshes with the renderer's depth buffer instead of \
                             sorting their triangles on the CPU",
                        );
                    if !m.missing.is_empty() {
                        ui.weak(format!(
                            "{} mesh files not found (their links drawn without them): {}",
                            m.missing.len(),
                            m.missing.join(", ")
                        ));
                    }
                });
            }
            Some(m) if !m.missing.is_empty() => {
                ui.weak(format!(
                    "the links are drawn as lines: {} mesh files not found ({})",
                    m.missing.len(),
                    m.missing.join(", ")
                ));
            }
            _ => {}
        }
        ui.checkbox(&mut self.show_force, "force polytope (eq. 16)")
            .on_hover_text(
                "the static tool forces the actuators hold against gravity, on its own scale",
            );
        ui.checkbox(
            &mut self.show_ellipsoids,
            "manipulability ellipsoids (what the paper argues against)",
        )
        .on_hover_text(
            "Yoshikawa's dynamic manipulability ellipsoids of E0 and Ev, on the polytopes' \
             scale, drawn as their principal ellipses",
        );
        if let Some(c) = self.export.ui(ui, "Export 3-D view…", &ARM_VIEW_ITEMS) {
            // The camera's direction, seen orthographically.
            let view = opspace_figures::ViewDirection {
                yaw: camera.yaw,
                pitch: camera.pitch,
            };
            let options = opspace_figures::ArmOptions {
                ellipsoids: self.show_ellipsoids,
            };
            let name = session.design().name();
            let stem = format!("{}-{}", slug(name), slug(ARM_VIEW_ITEMS[c.item].name));
            // The arm view with the pinned reference, as the view shows it.
            let reference = session.reference().map(|r| opspace_figures::Reference {
                chain: r.placed().chain(),
                q: r.placed().q(),
                name: r.design().name(),
            });
            self.export.deliver(&stem, c.format, || {
                let (chain, q) = (session.chain(), session.q());
                if c.item == 0 {
                    opspace_figures::chain_arm_view(chain, name, q, view, options, reference)
                } else {
                    opspace_figures::chain_polytopes_view(chain, name, q, view, options)
                }
                .map_err(|e| e.to_string())
            });
        }
        edit
    }
}

/// The manipulability ellipsoid of `m`'s translational rows at the tool, drawn as its three
/// principal ellipses (dashed look: thin strokes).
fn ellipsoid_ui(
    painter: &egui::Painter,
    proj: &Projector,
    m: &opspace::nalgebra::DMatrix<f64>,
    session: &Session,
    tool: DVec3,
    scale: f64,
    colour: Color32,
) {
    let stroke = Stroke::new(1.0, colour);
    for line in opspace_figures::principal_ellipses(session.chain(), m, tool, scale) {
        let points: Vec<Pos2> = line.iter().filter_map(|p| proj.point(*p)).collect();
        if points.len() > 1 {
            painter.add(Shape::line(points, stroke));
        }
    }
}

/// The capability slice: its reached cells as squares in their plane, its outline, and
/// its colour bar with its range above the cloud's in the bottom left.
fn slice_ui(
    painter: &egui::Painter,
    proj: &Projector,
    rect: Rect,
    slice: &SpatialSlice,
    visuals: &egui::Visuals,
) {
    let mut mesh = Mesh::default();
    for (corners, colour) in &slice.cells {
        let Some(screen) = corners
            .iter()
            .map(|p| proj.point(*p))
            .collect::<Option<Vec<Pos2>>>()
        else {
            continue;
        };
        let base = mesh.vertices.len() as u32;
        for p in screen {
            mesh.colored_vertex(p, *colour);
        }
        mesh.add_triangle(base, base + 1, base + 2);
        mesh.add_triangle(base, base + 2, base + 3);
    }
    painter.add(Shape::mesh(mesh));
    let outline: Option<Vec<Pos2>> = slice.outline.iter().map(|p| proj.point(*p)).collect();
    if let Some(outline) = outline {
        painter.add(Shape::closed_line(
            outline,
            Stroke::new(1.0, visuals.weak_text_color()),
        ));
    }
    legend_ui(painter, rect, 1, &slice.label, slice.range, visuals);
}

/// The workspace samples as small squares at their tool positions, coloured by `figure`
/// over its range in the cloud, with a colour bar and the range in the bottom left.
fn cloud_ui(
    painter: &egui::Painter,
    proj: &Projector,
    rect: Rect,
    points: &[CloudPoint],
    figure: Figure,
    visuals: &egui::Visuals,
    stride: usize,
) {
    let values: Vec<f64> = points.iter().map(|(_, s)| figure.plotted(s)).collect();
    let (lo, hi) = values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        return;
    }
    let span = if hi > lo { hi - lo } else { 1.0 };
    let mut mesh = Mesh::default();
    let half = 1.6;
    for ((p, _), v) in points.iter().zip(&values).step_by(stride.max(1)) {
        let Some(c) = proj.point(*p) else {
            continue;
        };
        if !v.is_finite() || !rect.contains(c) {
            continue;
        }
        let colour = crate::draw::colormap((v - lo) / span);
        mesh.add_colored_rect(
            Rect::from_center_size(c, egui::vec2(2.0 * half, 2.0 * half)),
            colour,
        );
    }
    painter.add(Shape::mesh(mesh));
    let label = format!("{} of {} workspace samples", figure.label(), points.len());
    legend_ui(painter, rect, 0, &label, (lo, hi), visuals);
}

/// A legend in the view's bottom left, `row` rows up: a colour bar from the low end to the
/// high end, then `label` and the range.
fn legend_ui(
    painter: &egui::Painter,
    rect: Rect,
    row: usize,
    label: &str,
    (lo, hi): (f64, f64),
    visuals: &egui::Visuals,
) {
    let text = format!(
        "{label}: {} … {}",
        crate::draw::fmt(lo),
        crate::draw::fmt(hi)
    );
    let font = egui::FontId::proportional(12.0);
    let galley = painter.layout_no_wrap(text.clone(), font.clone(), visuals.text_color());
    // The bar gives way to the text (down to a quarter of its width), and the text wraps
    // only where even then it would run past the view's edge.
    let (margin, gap) = (8.0, 6.0);
    let room = rect.width() - 2.0 * margin - gap;
    let width = (room - galley.size().x).clamp(40.0, 160.0);
    let bar = Rect::from_min_size(
        rect.left_bottom() + egui::vec2(margin, -26.0 - 20.0 * row as f32),
        egui::vec2(width, 10.0),
    );
    let galley = if galley.size().x > room - width {
        painter.layout(text, font, visuals.text_color(), (room - width).max(40.0))
    } else {
        galley
    };
    let at = bar.right_center() + egui::vec2(gap, -0.5 * galley.size().y);
    // On the panel's colour, so that it reads over the slice's colours and the meshes.
    let behind = bar
        .union(Rect::from_min_size(at, galley.size()))
        .expand(3.0);
    painter.rect_filled(behind, 3.0, visuals.panel_fill.gamma_multiply(0.85));
    crate::draw::colour_bar(painter, bar);
    painter.galley(at, galley, visuals.text_color());
}

/// The arm's reach at its zero configuration (the core's [`opspace::dynamics::ik::reach`]:
/// the path from the base through the joint origins to the tool), at least 0.1 m.
impl SpaceView {
    /// The arm's meshes: the URDF's geometry of a robot from a URDF or a preset, read once
    /// per arm; `None` for a chain written as a design file (it has no geometry).
    fn meshes_of(&mut self, session: &Session) -> Option<std::sync::Arc<RobotMeshes>> {
        let id = session.arm_id();
        if let Some((at, m)) = &self.meshes {
            if *at == id {
                return Some(std::sync::Arc::clone(m));
            }
        }
        let (text, label) = match session.source() {
            crate::session::Source::Preset(name) => {
                (opspace::model::presets::chain_preset_urdf(name)?, None)
            }
            crate::session::Source::Urdf { text, label } => (text.as_str(), Some(label.as_str())),
            crate::session::Source::Document => return None,
        };
        let imported =
            opspace::model::urdf::import(text, session.tip(), opspace::model::ToolTask::position())
                .ok()?;
        let files = crate::meshes::MeshFiles::for_urdf(label);
        let m = std::sync::Arc::new(RobotMeshes::of(
            &imported.visuals,
            &imported.collisions,
            session.chain().dof() + 1,
            &files,
        ));
        if !m.missing.is_empty() {
            log::warn!("mesh files not found: {}", m.missing.join(", "));
        }
        self.meshes = Some((id, std::sync::Arc::clone(&m)));
        Some(m)
    }
}

/// One triangle of the meshes as drawn: its squared distance to the eye, its corners in the
/// world and on the screen, and its colour lit by its facing to the eye.
struct LitFace {
    depth: f64,
    world: [DVec3; 3],
    screen: [Pos2; 3],
    colour: Color32,
}

/// The meshes' front faces at the configuration `k`, seen through `proj`, lit.
fn lit_faces(m: &RobotMeshes, k: &Kinematics, proj: &Projector) -> Vec<LitFace> {
    let mut faces = Vec::with_capacity(m.triangles() / 2);
    for (body, triangles) in m.bodies.iter().enumerate() {
        let (r, o) = crate::meshes::body_frame(k, body);
        for t in triangles {
            let [a, b, c] = t.corners.map(|p| o + r * p);
            let normal = (b - a).cross(c - a);
            let centroid = (a + b + c) / 3.0;
            let toward = proj.eye - centroid;
            let facing = normal.dot(toward);
            if facing <= 0.0 {
                continue;
            }
            let (Some(pa), Some(pb), Some(pc)) = (proj.point(a), proj.point(b), proj.point(c))
            else {
                continue;
            };
            let cos = facing / (normal.length() * toward.length()).max(1e-300);
            let light = 0.3 + 0.7 * cos;
            let channel = |x: f32| (f64::from(x) * light * 255.0).clamp(0.0, 255.0) as u8;
            let colour = Color32::from_rgb(channel(t.rgb[0]), channel(t.rgb[1]), channel(t.rgb[2]));
            faces.push(LitFace {
                depth: toward.length_squared(),
                world: [a, b, c],
                screen: [pa, pb, pc],
                colour,
            });
        }
    }
    faces
}

/// The meshes as one egui mesh: front faces only, far to near (the painter's order); and
/// how many triangles it holds.
fn mesh_shape(m: &RobotMeshes, k: &Kinematics, proj: &Projector) -> (Mesh, usize) {
    let mut faces = lit_faces(m, k, proj);
    faces.sort_by(|x, y| y.depth.total_cmp(&x.depth));
    let mut mesh = Mesh::default();
    mesh.reserve_triangles(faces.len());
    mesh.reserve_vertices(3 * faces.len());
    for f in &faces {
        let first = mesh.vertices.len() as u32;
        for p in f.screen {
            mesh.colored_vertex(p, f.colour);
        }
        mesh.add_triangle(first, first + 1, first + 2);
    }
    (mesh, faces.len())
}

/// The meshes for the GPU's depth buffer ([`crate::gl_meshes`]): the same front faces,
/// in no order, as vertices in normalised device coordinates; the box they cover on the
/// screen; and how many triangles.
fn mesh_vertices(m: &RobotMeshes, k: &Kinematics, proj: &Projector) -> (Vec<f32>, Rect, usize) {
    let faces = lit_faces(m, k, proj);
    let mut out = Vec::with_capacity(faces.len() * 3 * crate::gl_meshes::FLOATS);
    let mut bounds = Rect::NOTHING;
    for f in &faces {
        for (w, p) in f.world.iter().zip(f.screen) {
            bounds.extend_with(p);
            let c: DVec4 = proj.view_projection * w.extend(1.0);
            let [r, g, b, _] = f.colour.to_normalized_gamma_f32();
            out.extend_from_slice(&[
                (c.x / c.w) as f32,
                (c.y / c.w) as f32,
                (c.z / c.w) as f32,
                r,
                g,
                b,
            ]);
        }
    }
    (out, bounds, faces.len())
}

fn reach_of(session: &Session) -> f64 {
    let chain = session.chain();
    opspace::dynamics::ik::reach(chain, &vec![0.0; chain.dof()]).max(0.1)
}

/// A polygon's normal by Newell's method (unnormalised sums, robust for slivers).
fn newell(points: &[DVec3]) -> DVec3 {
    let mut n = DVec3::ZERO;
    for (i, p) in points.iter().enumerate() {
        n += p.cross(points[(i + 1) % points.len()]);
    }
    n.normalize_or_zero()
}

fn shade(c: Color32, light: f64, alpha: u8) -> Color32 {
    let f = |x: u8| (f64::from(x) * light).clamp(0.0, 255.0) as u8;
    Color32::from_rgba_unmultiplied(f(c.r()), f(c.g()), f(c.b()), alpha)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_camera_orbits_about_its_target_and_keeps_its_distance() {
        let mut c = Camera::framing(1.0);
        let before = c.eye();
        c.orbit(50.0, -20.0);
        let after = c.eye();
        assert!((before - c.target).length() - (after - c.target).length() < 1e-12);
        assert!((before - after).length() > 0.1);
        c.orbit(0.0, 1e6);
        assert!(c.pitch <= PITCH_LIMIT);
        let d = c.distance;
        c.zoom(100.0, 1.0);
        assert!(c.distance < d);
        c.zoom(-1e6, 1.0);
        assert!(c.distance <= 20.0);
    }

    #[test]
    fn the_target_projects_to_the_centre_and_points_behind_the_eye_do_not_project() {
        let c = Camera::framing(1.0);
        let rect = Rect::from_min_size(Pos2::new(10.0, 20.0), egui::vec2(400.0, 300.0));
        let p = c.projector(rect);
        let (centre, depth) = p.project(c.target).unwrap();
        assert!((centre - rect.center()).length() < 1e-3);
        assert!((depth - c.distance).abs() < 1e-9);
        let behind = c.eye() + (c.eye() - c.target);
        assert!(p.project(behind).is_none());
    }
}
