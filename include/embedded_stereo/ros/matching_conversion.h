// MatchingEvidence <-> embedded_stereo/Matching message (the `matching` topic between the
// disparity and confidence_filter nodelets).
#pragma once

#include <sensor_msgs/CameraInfo.h>
#include <std_msgs/Header.h>

#include "embedded_stereo/Matching.h"
#include "embedded_stereo/core/matching_evidence.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// Sizes the planes of `message` for a rows x cols pair (the mandatory ones, and the optional ones
// `request` asks for; the others empty) and points `evidence`'s planes at them, so that a backend
// computes straight into the message (MatchingEvidence::create keeps planes of the right size).
// Every plane of `evidence` is set anew: none keeps a view of an earlier message.
void matchIntoMessage(int rows, int cols, const EvidenceRequest& request, Matching* message,
                      MatchingEvidence* evidence);

// Fills `message` from `evidence`, with the header, the calibration of the pair and the
// backend's compute time (ms). A plane that already is the message's (matchIntoMessage) is not
// copied; any other is (optional planes empty when not computed).
void toMatchingMessage(const MatchingEvidence& evidence, const std_msgs::Header& header,
                       const sensor_msgs::CameraInfo& left_info,
                       const sensor_msgs::CameraInfo& right_info, float compute_time_ms,
                       Matching* message);

// Makes `evidence` view the planes of `message` WITHOUT copying: the planes are cv::Mat
// headers into message's image data, so `message` must outlive `evidence`'s use and the
// evidence must not be written to. Checks every plane (encoding, size equal to the
// disparity plane, step, data size), subpixel_scale == kSubpixelScale and the parameters
// (window_size odd >= 1, disparity_range >= 1). On error `evidence` is left unchanged.
Status viewMatchingMessage(const Matching& message, MatchingEvidence* evidence);

}  // namespace embedded_stereo
