"""The report's shared pieces: colours, the log line, number formatting, figure files and captions."""
import os
import time

import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402


COLORS = dict(A='tab:red', B='tab:green', C='tab:blue', D='tab:purple', cohfrict='tab:orange', moment='tab:orange', none='k')


def log(msg):
    print('[report %s] %s' % (time.strftime('%H:%M:%S'), msg), flush=True)


def _fmt(v, p=4):
    if v is None:
        return '—'
    if isinstance(v, bool):
        return 'yes' if v else 'no'
    if isinstance(v, float):
        return ('%.' + str(p) + 'g') % v
    return str(v)


def _save(fig, out, name):
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return name


FIGURE_CAPTIONS = {
    'case1_x.png': 'Case 1, position against time, 2D and 3D. What to see: A, C and D stop at the analytic star; B, '
                   'viscous, never stops and runs off it.',
    'case1_stop.png': 'Case 1, 3D, spin and rolling torque around the stop. What to see: C comes to rest; A and D chatter '
                      '(torque flipping sign every step at rest); B still rolls.',
    'case2_x.png': 'Case 2, rolling up a 10° slope, position against time. What to see: C stops and stays; A creeps back '
                   'down; B rolls back.',
    'case2_stop.png': 'Case 2, 3D, around the stop. What to see: C\'s torque settles at the value that holds the particle; '
                      'A\'s and D\'s flip and the particle creeps.',
    'sandpile_height.png': 'Reduced sandpile, height against time, beside Ai\'s full-size heights (hollow) and the experiment. '
                           'At this size the heights scale down; what to see is C\'s pile at rest while A\'s still sinks.',
    'sandpile_shapes.png': 'Reduced sandpile, the final piles. What to see: B\'s flat heap beside the steeper A and C.',
    'accuracy_cost.png': 'Accuracy against cost: the error of the stop time and distance against wall time per simulated '
                         'second, one line per class and case. What to see: the cheapest setting that reaches 1 % and 0.1 % '
                         '(dotted lines).',
    'sandpile_full_height.png': 'Full-size sandpile (record), height against time beside Ai\'s digitised heights and the '
                                'experiment. What to see: C level from 10 s near Ai\'s C; A lower and still sinking; B lowest.',
    'sandpile_full_piles.png': 'Full-size sandpile (record), each final pile. What to see: the angle of repose per class.',
    'sandpile_mu_r.png': 'Reduced sandpile against μ_r (yade-batch sweep): height and angle of repose. What to see: both grow '
                         'with μ_r for C and A.',
}


def figure_md(name):
    """A figure placed in its section, with the caption that says what to see in it."""
    caption = FIGURE_CAPTIONS.get(name, name)
    return '\n![%s](%s)\n\n*Figure `%s`: %s*\n' % (name, name, name, caption)


def collapsed(summary, body):
    """A long table folded in the HTML (<details>), its Markdown still rendered."""
    return '\n<details markdown="1"><summary>%s</summary>\n\n%s\n\n</details>\n' % (summary, body.strip())
