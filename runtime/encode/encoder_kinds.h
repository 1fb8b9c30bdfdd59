// Constructors of the concrete encoders, used by MakeEncoder (internal to runtime/encode).
#pragma once

#include <memory>

#include "runtime/encode/encoder.h"
#include "runtime/encode/nn_serialize.h"

namespace srl::runtime::encode {

std::unique_ptr<Encoder> MakeRawEncoder(const EncoderConfig& config);
std::unique_ptr<Encoder> MakePcaEncoder(const EncoderConfig& config);
std::unique_ptr<Encoder> MakeNetworkEncoder(const EncoderConfig& config, Rng& init);

/// The configuration fields that fix the weights' shapes, as stored in weight files.
Eigen::MatrixXd ShapeRecord(const EncoderConfig& config);
/// @throws WeightFileError unless `file` was written by an encoder of this kind and shape.
void CheckWeightFile(const WeightFile& file, const EncoderConfig& config);

/// @throws std::invalid_argument unless obs has input_size columns.
void CheckObservations(const Eigen::MatrixXd& obs, int input_size, std::string_view stage);

}  // namespace srl::runtime::encode
