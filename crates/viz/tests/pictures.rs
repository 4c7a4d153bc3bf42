//! The renderer, the colour maps and the plots against values computed by hand.

use stokes_complex::io::MeshData;
use stokes_complex::{FaceList, Image, InputError, generators};
use stokes_viz::{
    Mark, Plot, Scale, Series, Style, VizError, draw_face_field, draw_vertex_field, render,
    render_marked, vertex_function_colors, viridis,
};

fn px(img: &Image, x: usize, y: usize) -> [f64; 3] {
    [0, 1, 2].map(|c| img.get(x, y, c))
}

fn close(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    (0..3).all(|k| (a[k] - b[k]).abs() <= tol)
}

/// The unit square [0, 1]² in the plane z = 0, as two triangles.
fn square() -> MeshData {
    MeshData::new(
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ],
        FaceList::from_triangles(&[[0, 1, 2], [0, 2, 3]]),
    )
}

fn plain(w: usize, h: usize) -> Style {
    Style {
        width: w,
        height: h,
        edges: false,
    }
}

#[test]
fn a_flat_square_is_shaded_by_the_fixed_light_and_framed_to_95_percent() {
    let img = render(&square(), None, &plain(100, 100)).unwrap();
    // a flat mesh is seen straight down the z axis; the light is unit(0.3 right + 0.5 up +
    // view), so the Lambert factor of the normal (0, 0, 1) is 1 / |(0.3, 0.5, 1)|
    let lambert = 1.0 / (0.3f64 * 0.3 + 0.5 * 0.5 + 1.0).sqrt();
    let shade = 0.3 + 0.7 * lambert;
    let blue = [0.35, 0.55, 0.85].map(|c| c * shade);
    assert!(
        close(px(&img, 50, 50), blue, 1e-12),
        "{:?}",
        px(&img, 50, 50)
    );
    // the bounding radius is √2 / 2 and fills 95 % of half the side: the square's half-width
    // 0.5 covers 0.5 · 50 / (0.95 · √2 / 2) = 37.2 pixels from the centre
    let half = 0.5 * 50.0 / (0.95 * 0.5f64.sqrt());
    assert!((half - 37.216).abs() < 1e-3);
    for (x, inside) in [(14, true), (85, true), (11, false), (88, false)] {
        let p = px(&img, x, 50);
        assert_eq!(close(p, blue, 1e-12), inside, "x = {x}: {p:?}");
        if !inside {
            assert_eq!(p, [1.0, 1.0, 1.0], "x = {x}");
        }
    }
    // the corner is background
    assert_eq!(px(&img, 0, 0), [1.0; 3]);
}

#[test]
fn face_colours_edges_and_dots_land_where_they_should() {
    let mesh = square();
    let colours = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    let img = render(&mesh, Some(&colours), &plain(100, 100)).unwrap();
    // y grows down the picture: face 0 (below the diagonal y = x) is the lower right half
    let (lower_right, upper_left) = (px(&img, 70, 70), px(&img, 30, 30));
    assert!(
        lower_right[0] > 0.8 && lower_right[1] == 0.0,
        "{lower_right:?}"
    );
    assert!(
        upper_left[1] > 0.8 && upper_left[0] == 0.0,
        "{upper_left:?}"
    );
    // with edges, the diagonal is drawn dark
    let edged = render(
        &mesh,
        Some(&colours),
        &Style {
            edges: true,
            ..plain(100, 100)
        },
    )
    .unwrap();
    let d = px(&edged, 50, 50);
    assert!(d.iter().all(|&c| c < 0.5), "{d:?}");
    // a dot at the centre paints its own colour
    let dot = Mark::Dot {
        at: [0.5, 0.5, 0.0],
        radius: 4.0,
        color: [0.0, 0.0, 1.0],
    };
    let marked = render_marked(&mesh, Some(&colours), &plain(100, 100), &[dot]).unwrap();
    assert!(close(px(&marked, 50, 50), [0.0, 0.0, 1.0], 1e-12));
    // and a dark ring 4.5 pixels out (pixel centres at +0.5)
    assert!(px(&marked, 54, 50).iter().all(|&c| c < 0.2));
}

#[test]
fn bad_sizes_are_typed_errors() {
    assert!(matches!(
        render(&square(), None, &plain(0, 10)),
        Err(VizError::PictureSize {
            width: 0,
            height: 10
        })
    ));
    let sphere = generators::icosphere(1).unwrap();
    assert!(matches!(
        draw_vertex_field(&sphere, &[1.0, 2.0], &plain(10, 10)),
        Err(VizError::Input(InputError::LengthMismatch {
            what: "vertex values",
            got: 2,
            ..
        }))
    ));
    assert!(matches!(
        draw_face_field(&sphere, &[1.0], &plain(10, 10)),
        Err(VizError::Input(InputError::LengthMismatch {
            what: "face values",
            got: 1,
            ..
        }))
    ));
    // a face index out of range draws a blank picture, it does not panic
    let bad = MeshData::new(vec![[0.0; 3]; 3], FaceList::from_triangles(&[[0, 1, 7]]));
    let img = render(&bad, None, &plain(8, 8)).unwrap();
    assert!(img.data().iter().all(|&c| c == 1.0));
}

#[test]
fn viridis_ends_clamps_and_interpolates() {
    assert_eq!(viridis(0.0), [0.267, 0.005, 0.329]);
    assert_eq!(viridis(1.0), [0.993, 0.906, 0.144]);
    assert_eq!(viridis(-3.0), viridis(0.0));
    assert_eq!(viridis(7.0), viridis(1.0));
    assert_eq!(viridis(f64::NAN), [0.5; 3]);
    // t = 0.5 is halfway between the 4th and 5th of the eight anchors
    let mid = [
        0.5 * (0.153 + 0.122),
        0.5 * (0.498 + 0.633),
        0.5 * (0.558 + 0.530),
    ];
    assert!(close(viridis(0.5), mid, 1e-12));
    // dark to light: the luminance grows along the map
    let lum = |c: [f64; 3]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    for i in 0..20 {
        assert!(lum(viridis(i as f64 / 20.0)) < lum(viridis((i + 1) as f64 / 20.0)));
    }
}

#[test]
fn vertex_functions_map_their_range_onto_the_colour_map() {
    let mesh = square();
    // face 0 = (0, 1, 2) has mean 0; face 1 = (0, 2, 3) has mean 4/3
    let phi = [0.0, -1.0, 1.0, 3.0];
    let c = vertex_function_colors(&mesh, &phi).unwrap();
    // range [−1, 3]: mean 0 ↦ 1/4, mean 4/3 ↦ 7/12
    assert!(close(c[0], viridis(0.25), 1e-12));
    assert!(close(c[1], viridis(7.0 / 12.0), 1e-12));
    // a constant maps to 0
    let c = vertex_function_colors(&mesh, &[2.0; 4]).unwrap();
    assert_eq!(c, vec![viridis(0.0); 2]);
    assert_eq!(stokes_viz::to_bytes([1.0, 0.5, -2.0]), [255, 128, 0]);
}

#[test]
fn a_plot_has_one_polyline_per_series_with_its_points_in_order() {
    let plot = Plot {
        title: "rate".into(),
        x_label: "h".into(),
        y_label: "e".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series: vec![
            Series {
                label: "a".into(),
                points: vec![[0.1, 0.01], [0.01, 1e-4], [0.001, 1e-6]],
            },
            Series {
                label: "b".into(),
                points: vec![[0.1, 0.1], [0.001, 0.001]],
            },
        ],
    };
    let svg = plot.to_svg().unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    let lines: Vec<&str> = svg.lines().filter(|l| l.contains("<polyline")).collect();
    assert_eq!(lines.len(), 2);
    // the first series' x decreases, so its screen x decreases along the polyline
    let points = lines[0]
        .split("points=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    let xs: Vec<f64> = points
        .split_whitespace()
        .map(|p| p.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(xs.len(), 3);
    assert!(xs[0] > xs[1] && xs[1] > xs[2]);
    // a log axis over equal ratios spaces the points evenly
    assert!(((xs[0] - xs[1]) - (xs[1] - xs[2])).abs() < 1e-6);
    // both legend labels
    assert!(svg.contains(">a</text>") && svg.contains(">b</text>"));
}

/// A 6 × 6 square at z = 0.5 and a small triangle at z = −0.5 (so the view is 3-D).
fn slab() -> MeshData {
    let positions = vec![
        [-3.0, -3.0, 0.5],
        [3.0, -3.0, 0.5],
        [3.0, 3.0, 0.5],
        [-3.0, 3.0, 0.5],
        [2.9, 2.9, -0.5],
        [3.0, 2.9, -0.5],
        [3.0, 3.0, -0.5],
    ];
    let mut faces = FaceList::new();
    faces.push(&[0, 1, 2, 3]);
    faces.push(&[4, 5, 6]);
    MeshData::new(positions, faces)
}

#[test]
fn marks_share_the_camera_and_the_depth_of_the_faces() {
    let mesh = slab();
    let style = Style {
        width: 120,
        height: 90,
        edges: true,
    };
    let plain = render(&mesh, None, &style).unwrap();
    // no marks: exactly the picture of `render`
    assert_eq!(
        render_marked(&mesh, None, &style, &[]).unwrap().data(),
        plain.data()
    );
    let red = [1.0, 0.0, 0.0];
    let seg = |z: f64| Mark::Segment {
        a: [-0.5, 0.0, z],
        b: [0.5, 0.0, z],
        color: red,
        width: 3.0,
    };
    // under the square: hidden, nothing changes
    let hidden = render_marked(&mesh, None, &style, &[seg(-0.4)]).unwrap();
    assert_eq!(hidden.data(), plain.data());
    // on the square: drawn
    let shown = render_marked(&mesh, None, &style, &[seg(0.5)]).unwrap();
    let reds = (0..90 * 120)
        .filter(|&i| {
            let d = &shown.data()[3 * i..3 * i + 3];
            d[0] > 0.9 && d[1] < 0.1 && d[2] < 0.1
        })
        .count();
    assert!(reds > 10, "{reds} red pixels");
    // a dot on the square is drawn, one under it is not
    let dot = |z: f64| Mark::Dot {
        at: [0.0, 0.0, z],
        radius: 4.0,
        color: red,
    };
    assert_ne!(
        render_marked(&mesh, None, &style, &[dot(0.5)])
            .unwrap()
            .data(),
        plain.data()
    );
    assert_eq!(
        render_marked(&mesh, None, &style, &[dot(-0.4)])
            .unwrap()
            .data(),
        plain.data()
    );
}
