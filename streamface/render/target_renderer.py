"""The target renderer: a muscle-parameter vector (22,) -> an RGB image of the target face.

The target is a textured personal model (`streamface.target.Target`) drawn over its
photo, or, without one, the shaded generic model.
"""
from __future__ import annotations

import time

import numpy as np

from streamface.model.deform import Deformer
from streamface.model.face import load_generic
from streamface.render.cavity import FollowingCavity
from streamface.render.lip_carry import LipCarry
from streamface.render.lip_smooth import LipSmooth
from streamface.render.mouth_skin import MouthSkin
from streamface.render import jaw_skin
from streamface.render.unfold import Unfold
from streamface.render.framing import crop_affine, face_crop, texture_rect
from streamface.render.head_depth import HeadDepth
from streamface.render import closed_lids
from streamface.render.closed_lids import ShutLids
from streamface.render.eye_stretch import EyeStretch
from streamface.render.posed import PosedHead
from streamface.render.shut_layer import ShutLayer
from streamface.render.renderer import Renderer, View


#: How a photo target's head is drawn in depth (`TargetRenderer`'s head_depth).
HEAD_DEPTHS = ("real", "real-mouth", "real-generic", "relief")


class TargetRenderer:
    """Parameters -> image of a target: the shaded generic model, or a textured personal model.

    Parameters
    ----------
    size : (int, int) or None
        Output (width, height) in pixels; default: the target photo's with photo
        framing, else 512x512.
    target : Target or None
        The personal model and its photo (`streamface.target`); None: the generic model.
    samples : int
        Multisampling: 0 = off (fastest), 4 = smooth edges.
    ctx : moderngl.Context or None
        An OpenGL context to render in (a window's); default: a headless one.
    zones : str
        "shared", "shared", "exclusive" or "overlap": the generic model's zones when there is no target
        (a target's model has its own).
    framing : str
        "photo" (the whole photo) or "face" (a steady head-and-shoulders crop, fixed
        from the neutral fitted model; see `render.framing`). `crop` is the part of
        the photo shown, photo pixels (x0, y0, x1, y1), None without a target.
    shut_eyes : bool
        A photo target's closing lids fade to the photo's eyes shut (`render.closed_lids`);
        False: the photo's lids stretched over the opening only, as before.
    shut_fade_from : float or None
        The eyelid channel that fade starts from; None: `closed_lids.FADE_FROM` (0.5;
        `closed_lids.LATE_FADE_FROM`, 0.75: a closing eye's own slit alone up to there).
    shut_mask : str
        Which of the photo's eye pixels its shut-eye image fills (`closed_lids.MASKS`;
        `closed_lids.SHUT_MASK`, "whole": also the photo's inner corner beyond a short fitted
        one; "touching": as before).
    lip_carry : bool
        A photo target's outer lip rows are drawn carried with the mouth's corners
        (`render.lip_carry`); False: as the muscles alone move them, as before.
    lip_smooth : bool
        A photo target's lip rows are drawn with their rising and falling smoothed along
        each lip, so an opening tapers into the corners (`render.lip_smooth`); False: as
        the muscles and `lip_carry` move them, as before.
    lip_options : dict or None
        "vertical", "down": `render.lip_carry.LipCarry`'s (None: `lip_carry.CARRY_VERTICAL`,
        `CARRY_DOWN`); the rest, keyword arguments of `render.lip_smooth.LipSmooth` (passes).
    mouth_skin : bool
        A photo target's skin around the mouth is drawn carried with the mouth's corners
        (`render.mouth_skin`); False: as the muscles alone move it, as before.
    unfold : bool
        A photo target's folded skin triangles are smoothed out before drawing
        (`render.unfold`); False: drawn folded, as before.
    eye_stretch : bool
        A photo target's eyeballs stretched as its lids open wider than the photo's
        (`render.eye_stretch`); False: the eyeballs stay as the photo shows them, as before.
    eye_squeeze : bool
        ... and squeezed as they close (`EyeStretch` squeeze); False: only stretched.
    head_depth : str
        "real": a photo target is drawn at a real head's depth, turned with its relief
        doubled (`render.head_depth`), read across the photo's own face but in the mouth's
        area; "real-mouth": in the mouth's area too; "real-generic": read across the
        generic face (`head_depth.ACROSS`), the way before; "relief": at its model's depth
        tripled, before that.
        The generic model is always drawn at its own depth.
    lid_depth : bool
        With a real head depth, a photo target's upper lids are drawn ahead of its lower
        ones (`render.lid_depth`), so a nod does not read as the eyes opening; False: as before.
    jaw_outline : bool
        With a real head depth, a photo target's sides below the eye line fall away from
        its own outline, so the jaw narrowing to the chin lies as deep as the cheeks above
        (`head_depth.side_from`); False: from a fixed distance off the midline, as before.
    jaw_smooth : bool
        With jaw_outline, that fall smoothed over the mesh so a turned, nodded jaw does
        not fold edge-on into a crease (`head_depth.smooth_band`); False (the default): as before.
    corner_fall : float or None
        How much further behind the lips a photo target's mouth corners are drawn
        (`head_depth.corner_fall`; None: `head_depth.CORNER_FALL`; 0: as before).
    skirt_bend : bool
        The photo around the face follows a turn's and a nod's bending of the outline by
        `posed.BEND_FOLLOW` (the ears and hair move less than the face); False: as before.
    head_tip : float or None
        Degrees a photo target's head is drawn tipped back, its depth slanted so the chin
        lies nearer (`head_depth.HeadDepth`'s tip; None: `head_depth.TIP`; 0: as before).
    head_motion : str
        "whole": a photo's hair and ears move with its head, within soft limits of shift
        and scale; "outline": the photo around the face follows the outline only, within
        the earlier hard limits (`render.posed.HEAD_MOTIONS`).
    jaw : bool or None
        A photo target's skin under the mouth is drawn carried down with the lower lip, as
        a jaw would (`render.jaw_skin`); None: `jaw_skin.JAW` (off); False: as before.
    jaw_options : dict or None
        Keyword arguments of `render.jaw_skin.JawSkin` (share, reach, outline, skirt: whether
        the photo around the face follows the jaw's drop, `jaw_skin.SKIRT_FOLLOWS`).

    A target whose `mouth` is not "squeezed" (`streamface.target.MOUTH_MODES`) has its
    cavity bowl carried with the mouth's corners (`render.cavity`) and its teeth bands
    hung from the lips each frame; else the parts stay where the model was built (a
    photo target's at the drawn depth, `render.head_depth`, as its eyeballs).
    """

    def __init__(self, size: tuple[int, int] | None = None, target=None, samples: int = 4, ctx=None,
                 zones: str = "shared", framing: str = "photo", shut_eyes: bool = True, lip_carry: bool = True,
                 unfold: bool = True, head_depth: str = "real", eye_stretch: bool = True,
                 mouth_skin: bool = True, lip_smooth: bool = True, head_motion: str = "whole",
                 lid_depth: bool = True, eye_squeeze: bool = True, jaw: bool | None = None,
                 jaw_options: dict | None = None, jaw_outline: bool = True, jaw_smooth: bool = False,
                 corner_fall: float | None = None, shut_fade_from: float | None = None, shut_mask: str = closed_lids.SHUT_MASK,
                 head_tip: float | None = None, skirt_bend: bool = False, lip_options: dict | None = None):
        self.target = target
        self.crop = None                  # the part of the photo shown, photo pixels (x0, y0, x1, y1)
        w, h = self.output_size(size, target, framing)
        if target is None:
            model = load_generic(zones)
            self.renderer = Renderer(model, w, h, samples=samples, ctx=ctx)
        else:
            model = target.model
            ih, iw = target.image.shape[:2]
            self.renderer = Renderer(model, w, h, samples=samples, ctx=ctx)
            self.renderer.set_texture(target.image, target.texcoords, target.part_texcoords)
            crop = (0.0, 0.0, iw, ih) if framing == "photo" else \
                face_crop(target.to_image.to_image(np.zeros((1, 2)))[0], target.to_image.scale, (iw, ih), (w, h))
            self.renderer.set_view(View.from_affine(crop_affine(crop, (w, h), target.to_image.matrix())))
            self.renderer.set_background_rect(texture_rect(crop, (iw, ih)))
            self.crop = crop
        if head_depth not in HEAD_DEPTHS:
            raise ValueError(f"head_depth must be one of {', '.join(HEAD_DEPTHS)}, got {head_depth!r}")
        across = {"real-generic": "generic", "real-mouth": "photo-mouth"}.get(head_depth, "photo")
        self.depth = HeadDepth(model, across, lid_ahead=lid_depth, jaw_outline=jaw_outline,
                               jaw_smooth=jaw_smooth, corners=corner_fall, tip=head_tip) if target is not None and head_depth != "relief" \
            else None
        self.head = PosedHead(model, self.renderer, target, depth=self.depth, motion=head_motion, bend=skirt_bend)
        self.size = (w, h)
        self.deformer = Deformer(model)
        self._verts = np.empty_like(model.vertices)
        follow = target is not None and target.mouth != "squeezed" and "mouth_cavity" in model.parts
        self.cavity = FollowingCavity(model) if follow else None
        self.teeth = target.teeth if target is not None else None
        self._teeth_verts = self.teeth.part.vertices.copy() if self.teeth is not None else None
        lip_options = dict(lip_options or {})
        self.lip_carry = LipCarry(model, lip_options.pop("vertical", None), lip_options.pop("down", None)) if target is not None and lip_carry else None
        self.lip_smooth = LipSmooth(model, **lip_options) if target is not None and lip_smooth else None
        self.mouth_skin = MouthSkin(model) if target is not None and mouth_skin else None
        jaw = jaw_skin.JAW if jaw is None else bool(jaw)
        self.jaw = jaw_skin.JawSkin(model, **(jaw_options or {})) if target is not None and jaw else None
        self.unfold = Unfold(model) if target is not None and unfold else None
        self.eye_stretch = EyeStretch(model, squeeze=eye_squeeze) if target is not None and eye_stretch else None
        moving = {"mouth_cavity"} if self.cavity is not None else set()
        moving |= {"teeth"} if self.teeth is not None else set()
        self._part_out = {}                 # each moving part's drawn-depth buffer (K, 3), by name
        if self.depth is not None:          # a part that does not move is drawn at depth once
            for name, part in model.parts.items():      # (a stretched eyeball too, till it stretches)
                if name not in moving:
                    self.renderer.move_part(name, self.depth.part(name, part.vertices))
        self.shut_lids = None
        if target is not None and shut_eyes:
            fade = {} if shut_fade_from is None else {"fade_from": shut_fade_from}
            self.shut_lids = ShutLids(target, self.deformer, mask=shut_mask, **fade)
            balls = [n for n in ("eyeball_r", "eyeball_l") if n in model.parts]
            self._shut_layer = ShutLayer(self.renderer, self.shut_lids.image, self.shut_lids.triangles,
                                         balls if len(balls) == 2 else ())
            self.renderer.layers.append(self._shut_layer)

    @property
    def zones(self) -> str:
        """The model's zones ("shared", "shared", "shared", "exclusive" or "overlap")."""
        return self.deformer.model.zones

    @staticmethod
    def output_size(size, target, framing: str = "photo") -> tuple[int, int]:
        """The frame size: `size`, else the target photo's (photo framing), else 512x512."""
        if size:
            return tuple(size)
        if target is not None and framing == "photo":
            return target.image.shape[1], target.image.shape[0]
        return 512, 512

    def render(self, params: np.ndarray, pose: np.ndarray | None = None) -> np.ndarray:
        """Draw the target deformed by one parameter vector.

        The deformation's time is kept in `last_deform_s` (seconds).

        Parameters
        ----------
        params : ndarray, shape (22,)
            Muscle parameters, normalised as in `streamface.params`.
        pose : ndarray, shape (6,), or None
            The head's yaw, pitch, roll (degrees), x, y (eye distances) and scale (see
            `streamface.render.posed`); None: the head as in the photo.

        Returns
        -------
        ndarray, shape (H, W, 3), uint8
            The RGB image at `size` (W, H); the renderer's own buffer, overwritten by
            the next call (copy it to keep it).
        """
        t0 = time.perf_counter()
        self.deformer.apply(params, out=self._verts)
        if self.lip_carry is not None:
            self.lip_carry.apply(self._verts)
        if self.lip_smooth is not None:
            self.lip_smooth.apply(self._verts)
        if self.jaw is not None:
            self.jaw.apply(self._verts)
        if self.mouth_skin is not None:
            self.mouth_skin.apply(self._verts)
        if self.unfold is not None:
            self.unfold.apply(self._verts)
        if self.cavity is not None:
            self.renderer.move_part("mouth_cavity", self._in_depth("mouth_cavity", self.cavity.vertices(self._verts)))
        if self.teeth is not None:
            self.renderer.move_part("teeth", self._in_depth("teeth", self.teeth.vertices(self._verts, self._teeth_verts)))
        if self.eye_stretch is not None:
            for name, eyeball in self.eye_stretch.parts(self._verts, changed_only=True):
                self.renderer.move_part(name, self._in_depth(name, eyeball))
        if self.depth is not None:          # (nothing after this reads the skin's depth undrawn)
            self.depth.skin(self._verts, self._verts)
        verts = self._verts
        self.last_deform_s = time.perf_counter() - t0
        if self.shut_lids is not None:
            if self.shut_lids.update(params, self._verts):
                self._shut_layer.write(self.shut_lids.weights, self.shut_lids.uv, self.shut_lids.fades)
            else:
                self._shut_layer.active = False
        held = self.jaw is not None and not self.jaw.skirt_follows and self.head.skirt is not None
        outline = self.jaw.held(verts, self.head.skirt.outline) if held and pose is not None else None
        m, backdrop = self.head.frame(verts, pose, outline)
        if self.target is None:
            return self.renderer.render(verts, model_matrix=m)
        return self.renderer.render(verts, mode="textured", background_image=True,
                                    model_matrix=m, backdrop=backdrop)

    def _in_depth(self, name: str, vertices: np.ndarray) -> np.ndarray:
        """Any part's vertices (K, 3) at the drawn depth (`render.head_depth`), or as they
        are; written into that part's own buffer (made on its first call), reused each frame."""
        if self.depth is None:
            return vertices
        out = self._part_out.get(name)
        if out is None:
            out = self._part_out[name] = np.empty((len(vertices), 3), np.float32)
        return self.depth.part(name, vertices, out)
