//! Frame files: PNG/TIFF 8/16-bit RGB round trips, multi-page TIFF, output encoders, atomic
//! writes, natural ordering, and every kind of bad frame named by file.

use glare::imaging::{
    self, encode_png_gray16, encode_tiff_gray32f, natural_cmp, read_frame, read_frames,
    write_atomic, write_frame, write_tiff_pages, Frame, Plane, Recording,
};
use std::path::Path;

fn ramp(w: u32, h: u32, bits: u8, seed: u16) -> Frame {
    let max = if bits == 8 { 255u32 } else { 65535 };
    let data = (0..w * h * 3)
        .map(|i| ((i * 7919 + u32::from(seed) * 31) % (max + 1)) as u16)
        .collect();
    Frame::new(w, h, 3, bits, data).unwrap()
}

#[test]
fn png_and_tiff_round_trip_8_and_16_bit() {
    let dir = tempfile::tempdir().unwrap();
    for bits in [8u8, 16] {
        let f = ramp(37, 23, bits, 3);
        for ext in ["png", "tif", "TIFF"] {
            let p = dir.path().join(format!("f{bits}.{ext}"));
            write_frame(&p, &f).unwrap();
            let back = read_frame(&p).unwrap();
            assert_eq!(back, f, "{bits}-bit {ext}");
            assert_eq!(back.max_count(), if bits == 8 { 255 } else { 65535 });
        }
    }
}

#[test]
fn multi_page_tiff_pages_are_frames() {
    let dir = tempfile::tempdir().unwrap();
    let pages: Vec<Frame> = (0..5).map(|i| ramp(16, 9, 16, i)).collect();
    let p = dir.path().join("stack.tif");
    write_tiff_pages(&p, &pages).unwrap();
    assert_eq!(read_frames(&p).unwrap(), pages);
    let e = read_frame(&p).unwrap_err().to_string();
    assert!(e.contains("multi-page"), "{e}");
    let rec = Recording::open(&p).unwrap();
    assert_eq!(rec.frame_count(), 5);
    let names = std::sync::Mutex::new(Vec::new());
    rec.for_each_frame(&|n| n.ends_with("00003"), |r, input| {
        let ok = match input {
            imaging::FrameInput::Read(Ok(f)) => {
                assert_eq!(f, pages[r.page]);
                "read"
            }
            imaging::FrameInput::Skipped => "skipped",
            imaging::FrameInput::Read(Err(e)) => panic!("{e}"),
        };
        names.lock().unwrap().push((r.name, ok));
    });
    let mut names = names.into_inner().unwrap();
    names.sort();
    assert_eq!(
        names,
        vec![
            ("stack.00000".to_string(), "read"),
            ("stack.00001".to_string(), "read"),
            ("stack.00002".to_string(), "read"),
            ("stack.00003".to_string(), "skipped"),
            ("stack.00004".to_string(), "read"),
        ]
    );
}

#[test]
fn output_encoders_decode_to_the_same_values() {
    let plane = Plane {
        width: 5,
        height: 3,
        data: (0..15).map(|i| (i * 4000) as u16).collect::<Vec<u16>>(),
    };
    let bytes = encode_png_gray16(&plane).unwrap();
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    reader.next_frame(&mut buf).unwrap();
    let back: Vec<u16> = buf
        .chunks(2)
        .map(|b| u16::from_be_bytes([b[0], b[1]]))
        .collect();
    assert_eq!(back, plane.data);
    let fp = Plane {
        width: 4,
        height: 2,
        data: vec![-3.5f32, 0.0, 1.25, 65535.75, 1e-3, 7.0, -0.0, 42.0],
    };
    let bytes = encode_tiff_gray32f(&fp).unwrap();
    let mut dec = tiff::decoder::Decoder::new(std::io::Cursor::new(bytes)).unwrap();
    match dec.read_image().unwrap() {
        tiff::decoder::DecodingResult::F32(v) => assert_eq!(v, fp.data),
        _ => panic!("not float"),
    }
}

#[test]
fn atomic_writes_leave_no_temporary_files() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("sub/out.bin");
    write_atomic(&p, b"first").unwrap();
    write_atomic(&p, b"second").unwrap();
    assert_eq!(std::fs::read(&p).unwrap(), b"second");
    let left: Vec<_> = std::fs::read_dir(dir.path().join("sub")).unwrap().collect();
    assert_eq!(left.len(), 1);
    // a path that is a directory cannot be replaced: an error, and the directory stays
    assert!(write_atomic(dir.path(), b"x").is_err());
}

fn write_gray_png(path: &Path) {
    let plane = Plane {
        width: 4,
        height: 4,
        data: vec![1000u16; 16],
    };
    std::fs::write(path, encode_png_gray16(&plane).unwrap()).unwrap();
}

#[test]
fn bad_frames_are_named_with_what_was_found() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // a truncated PNG, garbage with a TIFF name, a gray PNG, an RGBA PNG, a gray TIFF,
    // a float RGB TIFF, an empty file
    let good = imaging::encode_png_rgb(&ramp(32, 32, 16, 1)).unwrap();
    std::fs::write(d.join("cut.png"), &good[..good.len() / 2]).unwrap();
    std::fs::write(d.join("junk.tif"), b"this is not a tiff at all").unwrap();
    write_gray_png(&d.join("gray.png"));
    {
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, 2, 2);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        enc.write_header()
            .unwrap()
            .write_image_data(&[0u8; 16])
            .unwrap();
        std::fs::write(d.join("rgba.png"), out).unwrap();
    }
    {
        let mut out = std::io::Cursor::new(Vec::new());
        tiff::encoder::TiffEncoder::new(&mut out)
            .unwrap()
            .write_image::<tiff::encoder::colortype::Gray16>(2, 2, &[1u16, 2, 3, 4])
            .unwrap();
        std::fs::write(d.join("gray.tiff"), out.into_inner()).unwrap();
        let mut out = std::io::Cursor::new(Vec::new());
        tiff::encoder::TiffEncoder::new(&mut out)
            .unwrap()
            .write_image::<tiff::encoder::colortype::RGB32Float>(1, 2, &[0.5f32; 6])
            .unwrap();
        std::fs::write(d.join("float.tiff"), out.into_inner()).unwrap();
    }
    std::fs::write(d.join("empty.png"), b"").unwrap();
    let expect = [
        ("cut.png", "corrupt PNG data"),
        ("junk.tif", "not a readable TIFF"),
        ("gray.png", "Grayscale"),
        ("rgba.png", "Rgba"),
        ("gray.tiff", "Gray(16)"),
        ("float.tiff", "RGB"),
        ("empty.png", "not a readable PNG"),
    ];
    for (name, want) in expect {
        let e = read_frame(&d.join(name)).unwrap_err().to_string();
        assert!(e.contains(name) && e.contains(want), "{name}: {e}");
    }
    let e = read_frame(&d.join("missing.png")).unwrap_err().to_string();
    assert!(e.contains("missing.png"), "{e}");
    let e = read_frame(&d.join("frame.jpg")).unwrap_err().to_string();
    assert!(e.contains(".png, .tif or .tiff"), "{e}");
}

#[test]
fn recordings_list_frames_in_natural_order_and_refuse_colliding_stems() {
    let dir = tempfile::tempdir().unwrap();
    for n in ["f10", "f2", "f1", "f02b"] {
        write_frame(&dir.path().join(format!("{n}.png")), &ramp(4, 4, 8, 0)).unwrap();
    }
    std::fs::write(dir.path().join("notes.txt"), "x").unwrap();
    std::fs::write(dir.path().join(".hidden.png"), "x").unwrap();
    let rec = Recording::open(dir.path()).unwrap();
    let names: Vec<String> = rec
        .files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["f1.png", "f2.png", "f02b.png", "f10.png"]);
    assert_eq!(rec.ignored.len(), 2);
    assert_eq!(natural_cmp("a9", "a10"), std::cmp::Ordering::Less);
    assert_eq!(natural_cmp("a010", "a9"), std::cmp::Ordering::Greater);
    write_frame(&dir.path().join("f2.tif"), &ramp(4, 4, 8, 0)).unwrap();
    let e = Recording::open(dir.path()).unwrap_err().to_string();
    assert!(
        e.contains("f2.png") && e.contains("f2.tif") && e.contains("collide"),
        "{e}"
    );
    let empty = tempfile::tempdir().unwrap();
    assert!(Recording::open(empty.path())
        .unwrap_err()
        .to_string()
        .contains("none found"));
    assert!(Recording::open(&empty.path().join("nope")).is_err());
}

#[test]
fn frame_constructor_checks() {
    assert!(Frame::new(0, 4, 3, 16, vec![]).is_err());
    assert!(Frame::new(2, 2, 3, 12, vec![0; 12]).is_err());
    assert!(Frame::new(2, 2, 3, 16, vec![0; 11]).is_err());
    assert!(Frame::new(2, 2, 3, 8, vec![256; 12]).is_err());
    let f = Frame::new(2, 1, 3, 8, vec![1, 2, 3, 4, 5, 6]).unwrap();
    assert_eq!(f.pixel(1, 0), &[4, 5, 6]);
}
