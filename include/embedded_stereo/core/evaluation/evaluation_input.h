// Conventions and input checks shared by the evaluation functions (ground truth, masks).
#pragma once

#include <cmath>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// Ground truth is CV_32FC1 in pixels; Middlebury stores 0 for "unknown", so a value is known
// when it is finite and > 0.
inline bool isKnownGroundTruth(float gt) { return std::isfinite(gt) && gt > 0.0f; }

// Checks a disparity (non-empty CV_32FC1), a ground truth (CV_32FC1, same size) and a mask
// (empty, or CV_8UC1 of the same size); the error names the offending image.
Status checkEvaluationInput(const cv::Mat& disparity, const cv::Mat& ground_truth,
                            const cv::Mat& mask);

// Mask (CV_8UC1, 255 / 0) of the pixels with known ground truth.
cv::Mat knownGroundTruthMask(const cv::Mat& ground_truth);

}  // namespace embedded_stereo
