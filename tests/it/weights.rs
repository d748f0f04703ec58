//! The wasm ships the GPN weights as byte planes (src/gpn/packed.rs), not as the files in
//! assets/. What it restores must be those files, bit for bit, tensor by tensor.


use candle_core::{safetensors::load_buffer, DType, Device};

fn original(small: bool) -> Vec<u8> {
    let path = if small { "assets/gpn-s.safetensors" } else { "assets/gpn.safetensors" };
    std::fs::read(concat!(env!("CARGO_MANIFEST_DIR"), "/").to_string() + path).unwrap()
}

#[test]
fn restored_files_equal_the_assets_byte_for_byte() {
    for small in [false, true] {
        let want = original(small);
        let got = nopa::gpn::shipped_bytes(small);
        assert_eq!(got.len(), want.len(), "small={small}: length");
        assert!(got == want, "small={small}: the restored file differs from assets/");
        assert_eq!(want, if small { nopa::gpn::SHIPPED_SMALL } else { nopa::gpn::SHIPPED });
    }
}

#[test]
fn restored_tensors_equal_the_f16_values_of_the_assets() {
    for small in [false, true] {
        let want = load_buffer(&original(small), &Device::Cpu).unwrap();
        let got = load_buffer(&nopa::gpn::shipped_bytes(small), &Device::Cpu).unwrap();
        assert_eq!(got.len(), want.len());
        let mut f16s = 0;
        for (name, w) in &want {
            let g = &got[name];
            assert_eq!((g.dtype(), g.dims()), (w.dtype(), w.dims()), "{name}");
            let bits = |t: &candle_core::Tensor| -> Vec<u32> {
                let t = t.flatten_all().unwrap();
                // f16 → f32 widening is exact and one-to-one (NaN payloads kept), so equal
                // f32 bits mean equal f16 bits.
                assert!(matches!(t.dtype(), DType::F16 | DType::F32), "{name}: dtype {:?}", t.dtype());
                t.to_dtype(DType::F32).unwrap().to_vec1::<f32>().unwrap().iter().map(|v| v.to_bits()).collect()
            };
            assert_eq!(bits(g), bits(w), "{name}: values differ");
            f16s += (w.dtype() == DType::F16) as usize;
        }
        assert!(f16s > 10, "small={small}: the file holds the f16 tensors");
    }
}

/// Every byte of a file lands somewhere in the planes and back, header or not, odd or even.
#[test]
fn unpack_inverts_pack_on_any_body_length() {
    let mut raw = vec![4u8, 0, 0, 0, 0, 0, 0, 0, b'{', b'}', b' ', b' '];
    for n in 0..9u8 {
        let packed = nopa::gpn::packed::pack(&raw);
        assert_eq!(nopa::gpn::packed::unpack(&packed), raw, "body of {n} bytes");
        raw.push(n.wrapping_mul(37));
    }
}

/// `Gpn::load` reads the tensors itself; they must be what candle's safetensors reader and
/// `to_dtype(F32)` made of both shipped files (as `VarBuilder::from_buffered_safetensors` did).
#[test]
fn own_reader_gives_candles_f32_tensors_bit_for_bit() {
    for small in [false, true] {
        let file = original(small);
        let want = load_buffer(&file, &Device::Cpu).unwrap();
        let got = nopa::gpn::tensors(&file).unwrap();
        assert_eq!(got.len(), want.len());
        for (name, w) in &want {
            let w = w.to_dtype(DType::F32).unwrap();
            let g = &got[name];
            assert_eq!((g.dtype(), g.dims()), (DType::F32, w.dims()), "{name}");
            let bits = |t: &candle_core::Tensor| -> Vec<u32> {
                t.flatten_all().unwrap().to_vec1::<f32>().unwrap().iter().map(|v| v.to_bits()).collect()
            };
            assert_eq!(bits(g), bits(&w), "{name}");
        }
    }
}

/// Every f16 bit pattern but the NaNs widens as candle's (`half`) conversion does.
#[test]
fn own_f16_widening_matches_candle_on_all_values() {
    let all: Vec<u8> = (0..=u16::MAX).flat_map(|h| h.to_le_bytes()).collect();
    let header = r#"{"x":{"dtype":"F16","shape":[65536],"data_offsets":[0,131072]}}"#;
    let mut file = (header.len() as u64).to_le_bytes().to_vec();
    file.extend_from_slice(header.as_bytes());
    file.extend_from_slice(&all);
    let want = load_buffer(&file, &Device::Cpu).unwrap()["x"].to_dtype(DType::F32).unwrap().to_vec1::<f32>().unwrap();
    let got = nopa::gpn::tensors(&file).unwrap()["x"].to_vec1::<f32>().unwrap();
    for (h, (g, w)) in got.iter().zip(&want).enumerate() {
        if w.is_nan() {
            assert!(g.is_nan(), "{h:#06x}");
        } else {
            assert_eq!(g.to_bits(), w.to_bits(), "{h:#06x}");
        }
    }
}

/// Damaged files are refused, not misread.
#[test]
fn own_reader_refuses_damaged_files() {
    let file = original(true);
    for cut in [0, 7, 8, 100, file.len() / 2, file.len() - 1] {
        assert!(nopa::gpn::tensors(&file[..cut]).is_err(), "cut at {cut}");
    }
    let mut longer = file.clone();
    longer.push(0);
    assert!(nopa::gpn::tensors(&longer).is_err(), "a trailing byte");
}
