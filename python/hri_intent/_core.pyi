"""
C++17/Eigen core of hri_intent (rotations, features, classifiers, fusion)
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Alignment', 'BayesThreshold', 'CoreValueError', 'DiscreteHmm', 'Engagement', 'EngagementParams', 'EngagementState', 'FusionConfig', 'GestureClassifier', 'HEAD_GRID_MAX_ERROR', 'HEAD_GRID_STEP_RAD', 'GestureConfig', 'GestureStream', 'HeadRepresentation', 'IntentModel', 'KnnClassifier', 'MEASURED_GAZE', 'MEASURED_HEAD', 'MEASURED_POSTURE', 'MissingPolicy', 'PART_LEFT_ARM', 'PART_RIGHT_ARM', 'PART_TRUNK', 'PeopleBatch', 'Pipeline', 'PipelineConfig', 'PostureFeature', 'SvcClassifier', 'axis_angle_to_matrix', 'euler_from_matrix_thesis', 'eye_contact_score', 'eye_off_camera_rad', 'face_direction_angles', 'face_direction_angles_from_thesis', 'face_forward', 'fuse_scores', 'gaze_point', 'gaze_score', 'local_maxima', 'local_minima', 'look_at_alignment', 'matrix_to_axis_angle', 'openface_angles_from_rotation', 'openface_rotation', 'openface_to_thesis_orientation', 'quaternion_to_matrix', 'rot_x', 'rot_y', 'rot_z', 'seen_from_back', 'segment_angles', 'segments_from_extrema', 'shoulder_width_px', 'shoulder_width_ratio', 'smooth_centered', 'smooth_cookbook', 'thesis_alignment', 'thesis_head_angles', 'thesis_head_angles_openface', 'vector_isa', 'window_weights']
class CoreValueError(ValueError):
    pass
class Alignment:
    """
    How the camera is turned to the head before the head rotation is read
    
    Members:
    
      published : the published code: R = Rp Rt Rh
    
      look_at : the rotation relative to the head-to-camera line
    """
    __members__: typing.ClassVar[dict[str, Alignment]]
    look_at: typing.ClassVar[Alignment]
    published: typing.ClassVar[Alignment]
    @typing.overload
    def __eq__(self, other: Alignment) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: Alignment) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class HeadRepresentation:
    """
    The head-pose features the head classifier reads
    
    Members:
    
      thesis_euler : the thesis's Euler angles (rad, frontal near +-pi)
    
      face_direction : wrap-safe yaw, pitch, roll (rad, 0 = frontal)
    """
    __members__: typing.ClassVar[dict[str, HeadRepresentation]]
    face_direction: typing.ClassVar[HeadRepresentation]
    thesis_euler: typing.ClassVar[HeadRepresentation]
    @typing.overload
    def __eq__(self, other: HeadRepresentation) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: HeadRepresentation) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class PostureFeature:
    """
    The posture feature the posture classifier reads
    
    Members:
    
      shoulder_width_px : thesis: shoulder width in pixels
    
      shoulder_width_ratio : shoulder width / torso length
    """
    __members__: typing.ClassVar[dict[str, PostureFeature]]
    shoulder_width_px: typing.ClassVar[PostureFeature]
    shoulder_width_ratio: typing.ClassVar[PostureFeature]
    @typing.overload
    def __eq__(self, other: PostureFeature) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: PostureFeature) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class MissingPolicy:
    """
    What an unmeasured modality contributes to the fusion
    
    Members:
    
      renormalize : the weighted mean of the measured modalities
    
      zero : score the missing modality 0
    
      face_required : no face = gaze and head 0, a missing posture dropped; the face's own score must reach the threshold too
    """
    __members__: typing.ClassVar[dict[str, MissingPolicy]]
    face_required: typing.ClassVar[MissingPolicy]
    renormalize: typing.ClassVar[MissingPolicy]
    zero: typing.ClassVar[MissingPolicy]
    @typing.overload
    def __eq__(self, other: MissingPolicy) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: MissingPolicy) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class EngagementState:
    """
    A person's engagement state (ROS4HRI's names)
    
    Members:
    
      unknown
    
      disengaged
    
      engaging
    
      engaged
    
      disengaging
    """
    __members__: typing.ClassVar[dict[str, EngagementState]]
    disengaged: typing.ClassVar[EngagementState]
    disengaging: typing.ClassVar[EngagementState]
    engaged: typing.ClassVar[EngagementState]
    engaging: typing.ClassVar[EngagementState]
    unknown: typing.ClassVar[EngagementState]
    @typing.overload
    def __eq__(self, other: EngagementState) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.SupportsInt | typing.SupportsIndex) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: EngagementState) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.SupportsInt | typing.SupportsIndex) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class FusionConfig:
    """
    Score-level fusion p = w_gaze gaze + w_posture posture + w_head head
    """
    missing: MissingPolicy
    def __init__(self, *, w_gaze: typing.SupportsFloat | typing.SupportsIndex = 0.47, w_posture: typing.SupportsFloat | typing.SupportsIndex = 0.38, w_head: typing.SupportsFloat | typing.SupportsIndex = 0.15, threshold: typing.SupportsFloat | typing.SupportsIndex = 0.45, missing: MissingPolicy = MissingPolicy.renormalize) -> None:
        ...
    def validate(self) -> None:
        """
        Raises ValueError on bad weights or threshold.
        """
    @property
    def threshold(self) -> float:
        """
        potential intent when the fused score >= this
        """
    @threshold.setter
    def threshold(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def w_gaze(self) -> float:
        ...
    @w_gaze.setter
    def w_gaze(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def w_head(self) -> float:
        ...
    @w_head.setter
    def w_head(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def w_posture(self) -> float:
        ...
    @w_posture.setter
    def w_posture(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class EngagementParams:
    """
    Engagement hysteresis, in seconds
    """
    def __init__(self, *, engage_after_s: typing.SupportsFloat | typing.SupportsIndex = 1.0, disengage_after_s: typing.SupportsFloat | typing.SupportsIndex = 1.5, max_gap_s: typing.SupportsFloat | typing.SupportsIndex = 0.5) -> None:
        ...
    def validate(self) -> None:
        ...
    @property
    def disengage_after_s(self) -> float:
        ...
    @disengage_after_s.setter
    def disengage_after_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def engage_after_s(self) -> float:
        ...
    @engage_after_s.setter
    def engage_after_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_gap_s(self) -> float:
        ...
    @max_gap_s.setter
    def max_gap_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class PipelineConfig:
    """
    The per-person streaming pipeline's settings
    """
    engagement: EngagementParams
    def __init__(self, *, engagement: EngagementParams = ..., gate_open: bool = False, person_unseen_s: typing.SupportsFloat | typing.SupportsIndex = 1.0, max_people: typing.SupportsInt | typing.SupportsIndex = 16, restart_without_face: bool = False) -> None:
        ...
    def validate(self) -> None:
        ...
    @property
    def gate_open(self) -> bool:
        """
        analyse gestures whatever the intent
        """
    @gate_open.setter
    def gate_open(self, arg0: bool) -> None:
        ...
    @property
    def max_people(self) -> int:
        """
        skeletons per frame beyond this are ignored
        """
    @max_people.setter
    def max_people(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def person_unseen_s(self) -> float:
        """
        a person unseen this long has left (s)
        """
    @person_unseen_s.setter
    def person_unseen_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class BayesThreshold:
    """
    1-D Bayes-risk threshold: positive at <= (or >=) threshold
    """
    def __init__(self, threshold: typing.SupportsFloat | typing.SupportsIndex, positive_below: bool) -> None:
        ...
    def classify(self, values: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.bool_]:
        ...
    @property
    def positive_below(self) -> bool:
        ...
    @property
    def threshold(self) -> float:
        ...
class KnnClassifier:
    """
    k-NN, uniform votes, identical to sklearn's KNeighborsClassifier
    """
    def __init__(self, X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], labels: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], k: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def predict(self, X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.int32]:
        ...
    def predict_proba(self, X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def classes(self) -> list[int]:
        ...
    @property
    def k(self) -> int:
        ...
    @property
    def n_features(self) -> int:
        ...
class SvcClassifier:
    """
    RBF SVC (libsvm one-vs-one, Platt), identical to sklearn's SVC
    """
    def __init__(self, support_vectors: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], n_support: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], dual_coef: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], intercept: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], prob_a: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], prob_b: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], classes: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], gamma: typing.SupportsFloat | typing.SupportsIndex, decision_function_shape: str = 'ovr') -> None:
        """
        Parameters in libsvm's internal convention (sklearn's _dual_coef_ / _intercept_); decision_function_shape as sklearn's SVC ('ovr' or 'ovo', used for three or more classes).
        """
    def decision_function(self, X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        """
        sklearn's SVC.decision_function in this model's decision_function_shape.
        """
    def predict(self, X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.int32]:
        ...
    def predict_proba(self, X: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def classes(self) -> list[int]:
        ...
    @property
    def decision_function_shape(self) -> str:
        ...
    @property
    def evaluation(self) -> str:
        """
        How decision values are computed: 'series' (1-D models whose kernel is smooth over the support vectors), else the vector kernels in use
        """
    @property
    def has_probability(self) -> bool:
        ...
    @property
    def n_features(self) -> int:
        ...
class PeopleBatch:
    """
    n people of one frame as arrays, checked once (absent values are placeholders with their flag cleared)
    """
    def __init__(self, *, face_present: typing.Annotated[numpy.typing.ArrayLike, numpy.bool_], head_position_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], head_rotation: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], gaze_left: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], gaze_right: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], eyes_valid: typing.Annotated[numpy.typing.ArrayLike, numpy.bool_], joints: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], body_present: typing.Annotated[numpy.typing.ArrayLike, numpy.bool_]) -> None:
        ...
    def __len__(self) -> int:
        ...
    @property
    def n(self) -> int:
        """
        number of people
        """
class IntentModel:
    """
    Everything the potential-intent detector needs at inference
    """
    def __init__(self, *, head_classifier: typing.Any, head_representation: HeadRepresentation, alignment: Alignment, posture_classifier: typing.Any, posture_feature: PostureFeature, gaze_threshold_m: typing.SupportsFloat | typing.SupportsIndex, use_eye_gaze: bool, eye_gaze_max_distance_m: typing.SupportsFloat | typing.SupportsIndex, min_joint_confidence: typing.SupportsFloat | typing.SupportsIndex, fusion: FusionConfig = ..., eye_aside_rad: typing.SupportsFloat | typing.SupportsIndex = float('inf'), eye_contact_width_rad: typing.SupportsFloat | typing.SupportsIndex = 0.05, head_grid_step_rad: typing.SupportsFloat | typing.SupportsIndex = 0.0, gaze_plane_max_distance_m: typing.SupportsFloat | typing.SupportsIndex = float('inf')) -> None:
        ...
    def score_features(self, head_features: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], gaze_distance_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], posture_feature: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> dict:
        """
        Scores from features (n people); NaN rows/values = modality not measured.
        """
    def score_people(self, people: PeopleBatch) -> dict:
        """
        One frame, n people: features, three scores, fused score and decision per person.
        """
    @property
    def alignment(self) -> Alignment:
        ...
    @property
    def eye_aside_rad(self) -> float:
        ...
    @property
    def eye_contact_width_rad(self) -> float:
        ...
    @property
    def eye_gaze_max_distance_m(self) -> float:
        ...
    @property
    def fusion(self) -> FusionConfig:
        ...
    @property
    def gaze_plane_max_distance_m(self) -> float:
        ...
    @property
    def gaze_threshold_m(self) -> float:
        ...
    @property
    def head_grid_nodes(self) -> tuple:
        """
        (nodes computed so far, nodes of the whole table) of the head classifier's table
        """
    @property
    def head_grid_step_rad(self) -> float:
        """
        the head classifier's table spacing (rad; 0: the exact kernel sum)
        """
    @property
    def head_representation(self) -> HeadRepresentation:
        ...
    @property
    def min_joint_confidence(self) -> float:
        ...
    @property
    def posture_feature(self) -> PostureFeature:
        ...
    @property
    def use_eye_gaze(self) -> bool:
        ...
class DiscreteHmm:
    """
    Categorical HMM in log space (hmmlearn CategoricalHMM parameters)
    """
    def __init__(self, startprob: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], transmat: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], emissionprob: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
    def decode(self, obs: typing.Annotated[numpy.typing.ArrayLike, numpy.int64]) -> tuple[float, numpy.typing.NDArray[numpy.int32]]:
        """
        (log probability of the best path, state path) (hmmlearn decode, viterbi).
        """
    def score(self, obs: typing.Annotated[numpy.typing.ArrayLike, numpy.int64]) -> float:
        """
        Forward log-likelihood (hmmlearn score).
        """
    @property
    def n_states(self) -> int:
        ...
    @property
    def n_symbols(self) -> int:
        ...
class GestureConfig:
    angles: str
    ignore_lowering: bool
    thesis_compatible: bool
    window: str
    def __init__(self) -> None:
        ...
    @property
    def filter_beta(self) -> float:
        ...
    @filter_beta.setter
    def filter_beta(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def filter_d_cutoff_hz(self) -> float:
        ...
    @filter_d_cutoff_hz.setter
    def filter_d_cutoff_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def filter_full_confidence(self) -> float:
        ...
    @filter_full_confidence.setter
    def filter_full_confidence(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def filter_min_cutoff_hz(self) -> float:
        ...
    @filter_min_cutoff_hz.setter
    def filter_min_cutoff_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gate_bw_per_s(self) -> float:
        ...
    @gate_bw_per_s.setter
    def gate_bw_per_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gate_close_fraction(self) -> float:
        ...
    @gate_close_fraction.setter
    def gate_close_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gate_px(self) -> float:
        ...
    @gate_px.setter
    def gate_px(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def hold_s(self) -> float:
        ...
    @hold_s.setter
    def hold_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def jump_bw(self) -> float:
        ...
    @jump_bw.setter
    def jump_bw(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def jump_bw_per_s(self) -> float:
        ...
    @jump_bw_per_s.setter
    def jump_bw_per_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_frames(self) -> int:
        ...
    @max_frames.setter
    def max_frames(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_gap_s(self) -> float:
        ...
    @max_gap_s.setter
    def max_gap_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_gesture_s(self) -> float:
        ...
    @max_gesture_s.setter
    def max_gesture_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_loglik_per_symbol(self) -> float:
        ...
    @min_loglik_per_symbol.setter
    def min_loglik_per_symbol(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_move_bw(self) -> float:
        ...
    @min_move_bw.setter
    def min_move_bw(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_segment_bw(self) -> float:
        ...
    @min_segment_bw.setter
    def min_segment_bw(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def reject_margin(self) -> float:
        ...
    @reject_margin.setter
    def reject_margin(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def speed_span_s(self) -> float:
        ...
    @speed_span_s.setter
    def speed_span_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def split_penalty(self) -> float:
        ...
    @split_penalty.setter
    def split_penalty(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def still_end_raised_s(self) -> float:
        ...
    @still_end_raised_s.setter
    def still_end_raised_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def still_end_s(self) -> float:
        ...
    @still_end_s.setter
    def still_end_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def thesis_dt_s(self) -> float:
        ...
    @thesis_dt_s.setter
    def thesis_dt_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trunk_gate_bw_per_s(self) -> float:
        ...
    @trunk_gate_bw_per_s.setter
    def trunk_gate_bw_per_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trunk_gate_px(self) -> float:
        ...
    @trunk_gate_px.setter
    def trunk_gate_px(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wave_hand_above_shoulder_bw(self) -> float:
        ...
    @wave_hand_above_shoulder_bw.setter
    def wave_hand_above_shoulder_bw(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def handshake_other_hand_below_shoulder_bw(self) -> float:
        ...
    @handshake_other_hand_below_shoulder_bw.setter
    def handshake_other_hand_below_shoulder_bw(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def pray_hold_s(self) -> float:
        ...
    @pray_hold_s.setter
    def pray_hold_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wave_max_half_period_s(self) -> float:
        ...
    @wave_max_half_period_s.setter
    def wave_max_half_period_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wave_min_half_period_s(self) -> float:
        ...
    @wave_min_half_period_s.setter
    def wave_min_half_period_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wave_min_swing_bw(self) -> float:
        ...
    @wave_min_swing_bw.setter
    def wave_min_swing_bw(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wave_min_turns(self) -> int:
        ...
    @wave_min_turns.setter
    def wave_min_turns(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def wave_swings(self) -> int:
        ...
    @wave_swings.setter
    def wave_swings(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def window_frames(self) -> int:
        ...
    @window_frames.setter
    def window_frames(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def window_s(self) -> float:
        ...
    @window_s.setter
    def window_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class GestureClassifier:
    """
    Segment classifier + HMM bank for finished gestures
    """
    def __init__(self, segment_classifier: typing.Any, models: collections.abc.Sequence[DiscreteHmm], no_gesture_index: typing.SupportsInt | typing.SupportsIndex, end_symbol: typing.SupportsInt | typing.SupportsIndex, config: GestureConfig, high_hand_rules: collections.abc.Sequence[typing.Annotated[collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], "FixedSize(3)"]] = [], model_names: collections.abc.Sequence[str] = [], collapse_repeats: bool = True) -> None:
        """
        high_hand_rules: (from_model, to_model, arm 0=right 1=left) applied when the arm's hand rose above config.wave_hand_above_shoulder_bw; model_names: the models' gesture names (handshake_right, ..., bow, pray), which turn on the default mode's structure checks; collapse_repeats: immediate label repeats are one symbol, as the models were trained
        """
    def classify(self, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], joints: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> dict:
        """
        Classify one finished gesture (frames in time order).
        """
    def classify_all(self, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], joints: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> list:
        """
        All gestures of one finished movement (label sequence split by the bank).
        """
    def classify_labels(self, labels: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]) -> dict:
        ...
class GestureStream:
    """
    Per-person streaming gesture detector
    """
    def __init__(self, classifier: GestureClassifier) -> None:
        ...
    def feed(self, t: typing.SupportsFloat | typing.SupportsIndex, joints: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> list:
        """
        Feed one frame; returns the gestures of a movement that just ended (often []).
        """
    def feed_many(self, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], joints: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> list:
        """
        Feed a whole recording; returns the gestures that ended.
        """
    def flush(self) -> list:
        ...
    def reset(self) -> None:
        ...
    @property
    def last_filtered(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        The last frame's joints after filtering (25, 3); missing joints (0, 0, 0).
        """
    @property
    def movement(self) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        """
        The movement in progress as kept (filtered, gaps bridged): (t (n,), joints (n, 25, 3)).
        """
    @property
    def peak_buffered_frames(self) -> int:
        ...
    @property
    def recording(self) -> bool:
        ...
    @property
    def skipped_frames(self) -> int:
        ...
class Engagement:
    """
    Engagement hysteresis (evidence level in [0, 1], seconds)
    """
    def __init__(self) -> None:
        ...
    def restart(self) -> None:
        """
        The evidence of a person not yet engaged starts again from 0.
        """
    def update(self, params: EngagementParams, t: typing.SupportsFloat | typing.SupportsIndex, potential_intent: bool) -> bool:
        """
        Advance to t (s); True when `engaged` changed.
        """
    @property
    def engaged(self) -> bool:
        ...
    @property
    def level(self) -> float:
        ...
    @property
    def state(self) -> EngagementState:
        ...
class Pipeline:
    """
    Per-person potential intent, engagement and gestures over frames
    """
    def __init__(self, intent_model: IntentModel, gesture_classifier: GestureClassifier, config: PipelineConfig = ...) -> None:
        ...
    def engagement(self, person: typing.SupportsInt | typing.SupportsIndex) -> typing.Any:
        """
        (engaged, state, level) of an active person, or None
        """
    def finish(self) -> list:
        ...
    def leave(self, t: typing.SupportsFloat | typing.SupportsIndex, ids: typing.Annotated[numpy.typing.ArrayLike, numpy.int32]) -> list:
        """
        These people have left at t (s), whatever person_unseen_s says (a scene cut): person_left events; ids not active are ignored.
        """
    def replay(self, t: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], ids: typing.Annotated[numpy.typing.ArrayLike, numpy.int32], joints: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], finish: bool = True) -> list:
        """
        Landmark frames (no faces) through the pipeline; events. finish=False keeps the movements in progress (feed a long stream in chunks).
        """
    def step(self, t: typing.SupportsFloat | typing.SupportsIndex, ids: typing.Annotated[numpy.typing.ArrayLike, numpy.int32], people: PeopleBatch) -> tuple[dict, list]:
        """
        One frame: (scores dict of arrays, events list).
        """
    @property
    def n_active(self) -> int:
        ...
    @property
    def skipped_frames(self) -> int:
        ...
def axis_angle_to_matrix(rotvec: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    Rotation vector (axis * angle, rad) -> 3x3 matrix.
    """
def euler_from_matrix_thesis(R: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    Thesis Euler extraction: (x, y, z) with R = Rz(z) Ry(y) Rx(x).
    """
def face_direction_angles(head_position_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], head_rotation: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    Wrap-safe (yaw, pitch, roll) in rad, 0 = frontal.
    """
def face_direction_angles_from_thesis(thesis_angles: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Wrap-safe (yaw, pitch, roll) from thesis features; (3,) or (n, 3).
    """
def face_forward(head_rotation: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    ...
def eye_contact_score(angle_rad: typing.SupportsFloat | typing.SupportsIndex, aside_rad: typing.SupportsFloat | typing.SupportsIndex, width_rad: typing.SupportsFloat | typing.SupportsIndex) -> float:
    """
    1 / (1 + exp((angle - aside) / width)): 0.5 at aside_rad, 1 for an infinite aside_rad.
    """
def eye_off_camera_rad(head_position_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], gaze_left: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], gaze_right: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
    """
    Angle (rad) between the mean eye vector and the line to the camera; NaN if undefined.
    """
def fuse_scores(gaze: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], head: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], posture: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], fusion: FusionConfig = ...) -> dict:
    """
    Score-level fusion of (n,) arrays; NaN = modality not measured.
    """
def gaze_point(head_position_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], gaze_dir: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[float, float, float, bool]:
    """
    (x_m, y_m, distance_m, hits_plane).
    """
def gaze_score(distance_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], threshold_m: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    Thesis score mapping around the gaze threshold.
    """
def local_maxima(x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> list[int]:
    ...
def local_minima(x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> list[int]:
    ...
def look_at_alignment(head_position_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    Ra with Ra e_z = p / |p| and no roll.
    """
def matrix_to_axis_angle(R: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    """
    3x3 rotation -> rotation vector with angle in [0, pi].
    """
def openface_angles_from_rotation(R: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    ...
def openface_rotation(rx_rad: typing.SupportsFloat | typing.SupportsIndex, ry_rad: typing.SupportsFloat | typing.SupportsIndex, rz_rad: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    OpenFace head rotation R = Rx Ry Rz.
    """
def openface_to_thesis_orientation(rx_rad: typing.SupportsFloat | typing.SupportsIndex, ry_rad: typing.SupportsFloat | typing.SupportsIndex, rz_rad: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    openface2_ros orientation Ry(pi) Rz(-Rz) Ry(Ry) Rx(-Rx).
    """
def quaternion_to_matrix(xyzw: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    Quaternion (x, y, z, w) -> 3x3 matrix (normalised first).
    """
def rot_x(angle_rad: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    Rotation about x (right-handed).
    """
def rot_y(angle_rad: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    Rotation about y (right-handed).
    """
def rot_z(angle_rad: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
    """
    Rotation about z (right-handed).
    """
def seen_from_back(joints: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], min_confidence: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Any:
    """
    1.0 for a body seen from the back (right shoulder image-right of the left, or ears without nose and eyes), else 0.0.
    """
def segment_angles(joints_begin: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], joints_end: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], parts: typing.SupportsInt | typing.SupportsIndex, convention: str = 'published') -> list[float]:
    """
    [theta1, theta2, phi1, phi2, lambda] in degrees; parts: 1 right arm, 2 left arm, 4 trunk.
    """
def segments_from_extrema(x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], split_at_rest: bool = False) -> list[tuple[int, int]]:
    """
    (start, end) frame pairs, one per local maximum, split at the deepest minimum between maxima (or, with split_at_rest, in the middle of a run of exact zeros between them).
    """
def shoulder_width_px(joints: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], min_confidence: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Any:
    """
    |x_RShoulder - x_LShoulder| (px), NaN if missing; (25,3) or (n,25,3).
    """
def shoulder_width_ratio(joints: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], min_confidence: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Any:
    """
    Shoulder width / torso length (negative seen from the back), NaN if undefined.
    """
def smooth_centered(x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], window_len: typing.SupportsInt | typing.SupportsIndex, window: str = 'bartlett') -> list[float]:
    """
    Smoothing aligned with x (len(x) samples).
    """
def smooth_cookbook(x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], window_len: typing.SupportsInt | typing.SupportsIndex, window: str = 'bartlett') -> list[float]:
    """
    SciPy-cookbook smooth(): reflect-padded, normalised-window convolution (len(x) + n - 1 samples).
    """
def thesis_alignment(head_position_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[float, float, typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]]:
    """
    Published camera-to-head alignment: (pan, tilt, Rp, Rt).
    """
def thesis_head_angles(head_position_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], head_rotation: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], alignment: Alignment = Alignment.published) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    ...
def thesis_head_angles_openface(pose_T_mm: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], pose_R_rad: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], alignment: Alignment = Alignment.published) -> numpy.typing.NDArray[numpy.float64]:
    """
    Thesis head features from OpenFace pose_T (mm) and pose_R (rad); (3,) or (n, 3).
    """
def vector_isa() -> str:
    """
    The vector instructions the SVM and HMM kernels use on this CPU: 'avx512f', 'avx2+fma', 'neon' or 'portable'.
    """
def window_weights(window: str, n: typing.SupportsInt | typing.SupportsIndex) -> list[float]:
    ...
HEAD_GRID_MAX_ERROR: float = 0.0001
HEAD_GRID_STEP_RAD: float = 0.05
MEASURED_GAZE: int = 1
MEASURED_HEAD: int = 2
MEASURED_POSTURE: int = 4
PART_LEFT_ARM: int = 2
PART_RIGHT_ARM: int = 1
PART_TRUNK: int = 4
__version__: str = '0+unknown'
