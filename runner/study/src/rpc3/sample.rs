//! How one stored sample is encoded: DATA_TYPE (16-bit scaled integer or 32-bit IEEE float)
//! and the byte order named by FORMAT.

/// DATA_TYPE: how samples are stored.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DataType {
    /// SHORT_INTEGER: 16-bit integers, value = integer × SCALE.CHAN_n. What every RPC III
    /// program reads; costs a quantisation error of at most SCALE/2 per sample.
    ShortInteger,
    /// FLOATING_POINT: 32-bit IEEE floats in engineering units (not read by RPC III 5.0x).
    FloatingPoint,
}

impl DataType {
    pub fn header_name(self) -> &'static str {
        match self {
            DataType::ShortInteger => "SHORT_INTEGER",
            DataType::FloatingPoint => "FLOATING_POINT",
        }
    }

    pub fn from_header_name(name: &str) -> Option<DataType> {
        [DataType::ShortInteger, DataType::FloatingPoint].into_iter().find(|t| t.header_name() == name)
    }

    pub fn bytes(self) -> usize {
        match self {
            DataType::ShortInteger => 2,
            DataType::FloatingPoint => 4,
        }
    }
}

/// FORMAT: the byte order of binary data.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ByteOrder {
    /// BINARY_IEEE_LITTLE_END (also plain BINARY, as PC-era writers use it).
    Little,
    /// BINARY_IEEE_BIG_END, from workstation-era controllers.
    Big,
}

impl ByteOrder {
    pub fn header_name(self) -> &'static str {
        match self {
            ByteOrder::Little => "BINARY_IEEE_LITTLE_END",
            ByteOrder::Big => "BINARY_IEEE_BIG_END",
        }
    }

    pub fn from_header_name(name: &str) -> Option<ByteOrder> {
        match name {
            "BINARY_IEEE_LITTLE_END" | "BINARY" => Some(ByteOrder::Little),
            "BINARY_IEEE_BIG_END" => Some(ByteOrder::Big),
            _ => None,
        }
    }
}

/// Decodes the sample starting at `bytes[0]`; integers come back unscaled.
pub(crate) fn decode(bytes: &[u8], data_type: DataType, order: ByteOrder) -> f64 {
    match (data_type, order) {
        (DataType::ShortInteger, ByteOrder::Little) => f64::from(i16::from_le_bytes([bytes[0], bytes[1]])),
        (DataType::ShortInteger, ByteOrder::Big) => f64::from(i16::from_be_bytes([bytes[0], bytes[1]])),
        (DataType::FloatingPoint, ByteOrder::Little) => {
            f64::from(f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]))
        }
        (DataType::FloatingPoint, ByteOrder::Big) => {
            f64::from(f32::from_be_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]))
        }
    }
}

/// A stored value ready to encode: an integer count or a float.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Stored {
    Integer(i16),
    Float(f32),
}

pub(crate) fn encode(value: Stored, order: ByteOrder, out: &mut [u8]) {
    match (value, order) {
        (Stored::Integer(q), ByteOrder::Little) => out[..2].copy_from_slice(&q.to_le_bytes()),
        (Stored::Integer(q), ByteOrder::Big) => out[..2].copy_from_slice(&q.to_be_bytes()),
        (Stored::Float(x), ByteOrder::Little) => out[..4].copy_from_slice(&x.to_le_bytes()),
        (Stored::Float(x), ByteOrder::Big) => out[..4].copy_from_slice(&x.to_be_bytes()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_bytes() {
        assert_eq!(decode(&[0x01, 0x80], DataType::ShortInteger, ByteOrder::Little), -32767.0);
        assert_eq!(decode(&[0x80, 0x01], DataType::ShortInteger, ByteOrder::Big), -32767.0);
        // 1.5f32 = 0x3FC00000
        assert_eq!(decode(&[0, 0, 0xC0, 0x3F], DataType::FloatingPoint, ByteOrder::Little), 1.5);
        assert_eq!(decode(&[0x3F, 0xC0, 0, 0], DataType::FloatingPoint, ByteOrder::Big), 1.5);
        let mut out = [0u8; 4];
        encode(Stored::Float(1.5), ByteOrder::Big, &mut out);
        assert_eq!(out, [0x3F, 0xC0, 0, 0]);
        encode(Stored::Integer(-2), ByteOrder::Little, &mut out);
        assert_eq!(out[..2], [0xFE, 0xFF]);
    }

    #[test]
    fn header_names() {
        assert_eq!(ByteOrder::from_header_name("BINARY"), Some(ByteOrder::Little));
        assert_eq!(ByteOrder::from_header_name("ASCII"), None);
        assert_eq!(DataType::from_header_name("FLOATING_POINT"), Some(DataType::FloatingPoint));
        assert_eq!(DataType::from_header_name("DOUBLE"), None);
    }
}
