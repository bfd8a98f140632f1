"""The forms that ask or grant permission or agreement (CONSENT): "may i", "is it ok if",
"do you mind if", "are you happy to", agreement tags after a plan or an exam announcement, grants.
One regular expression per form, over text already normalised by rules.normalise. Pure: no I/O."""
from __future__ import annotations

import re

from services.gsd.rule_words import ACT, BARE_GO, LEAD

MAY_I = re.compile(r"\b(may|can|could|might|shall) (i|we)(?: just| quickly| please| now| also| then| [a-z]+ly(?=,)|,)* "
                    r"(have a (quick |little |closer )?(look|listen|feel|peek)|take a (quick |little |closer )?(look|"
                    r"listen|feel|peek)|examine|feel|listen|look (at|in|inside|into)|press|touch|take (your|some|a) "
                    r"(blood|temperature|pulse|swab|sample|photo|picture)|do (a|an|the|some) (quick |brief )?(exam|"
                    r"physical|examination|test|swab|check)|record|refer|share|speak to (your|the)|talk to (your|the)|"
                    r"put (a|the|this|some)|give you|start you|move your|lift your|bend your|use (the|this|a)|pop|weigh|"
                    r"measure|shine|tap|test your|check your (chest|tummy|blood pressure|pulse|ears|throat|reflexes|"
                    r"eyes|feet|skin|knee|back|heart|breathing)|go ahead|proceed|carry on|continue|start the|"
                    r"come in|sit in|inject|vaccinate|operate|scan)\b")
_Q_SUBJ = r"(is it|would it be|will it be|is that|would that be|is everything|are we)"
_OK_WORD = r"( alright| all right| ok| okay| fine| good| cool)( with you)?"
# "is it / it's ok if i ..." asks; a bare "to" asks only as a question ("it's fine to take the ibuprofen" advises)
OK_IF = re.compile(r"\b(" + _Q_SUBJ[:-1] + r"|it's|that's)" + _OK_WORD + r"( if (i|we)| for (me|us|my \w+|the \w+|"
                   r"our \w+|a \w+|him|her|them|(dr|doctor|nurse) \w+|one of (my|our) \w+) to)|" + _Q_SUBJ + _OK_WORD
                   + r" to(?! (meet|see|hear|know|be|have you|talk to you)\b))\b")
MIND_IF = re.compile(r"\b(do|would|will) you mind if (i|we)\b|^(?:(?:so|okay|ok|alright|right|well|now)[,.]?\s+)*if you don't mind,? "
                     r"(i'm|i'll|i'd|i will|i am|we'll|we're)\b")
HAPPY = re.compile(r"\b((are|would|will|do|is) (you|you both|you two|both of you|everyone|everybody|we all|your (mum|mom|dad|mother|father|husband|wife|partner))( still| now)?"
                    r" (be |feel )?(happy|ok|okay|alright|all right|comfortable|fine|"
                    r"agreeable|willing|content|in agreement)( for me| for us| for (dr|doctor|nurse|my colleague|my student|the students?|a student|him|her|them|(this|that|it) to|[a-z]+ to (sit|join|stay|watch|listen|observe|examine|come))\b| (to|with) (me|us) [a-z]+ing\b| with me| with us| if i| if we| with (that|this|"
                    r"the|an|a|having|being|going)| to (go ahead|proceed|have|let|be examined|try|take|start|see|"
                    r"continue|carry on|be referred|get|show)| (showing|letting|having|being))|"
                    r"(we're|we are|are we) (ok|okay|alright|all right|good) to|"
                    r"happy to (go ahead|proceed|continue|carry on)\b|"
                    # a relative answering for the patient: "she's happy to have the injection", "mum's fine with you having a look"
                    r"\b(he's|she's|they're|they are|[a-z]+'s) (fine|happy|okay|ok|alright) (with you [a-z]+ing|for you to|to have)\b)")
PERMISSION = re.compile(r"(?<!withdraw )(?<!withdrawing )\b(your (permission|consent|verbal consent)|give (me )?(your )?(permission|consent)|"
                         r"consent (to|for)|permission (to|for)|do i have your|agree to (have|having|be|us|me|"
                         r"the|this))\b")
TAIL_OK = re.compile(r"(if (that's|that is|it's|it is|thats|that'd be|that would be) (ok|okay|alright|all right|"
                      r"fine|good)|if you('re| are)? (ok|okay|happy|comfortable|alright|fine) with (that|it|this)|"
                      r"if you don't mind|if that suits you|if you'll let me|with your permission)\W*$")
GRANT = re.compile(r"^(?!no\b)" + BARE_GO + LEAD + r"(go ahead|go right ahead|by all means|you may(?=\W*$)|yes you can|"
                    r"of course you can|course you can|that's fine,? go ahead|sure,? go ahead)\b(?! and)(?! with)"
                    r"(?!,? (and )?(just )?" + ACT + r"\b)")
ASK_OK_END = re.compile(r"(is that|would that be|is this|that|will that be|does that sound) (ok|okay|alright|all right|"
                         r"fine|good)( with you| for you| by you| to you)?(,? \w+)?( before (i|we) (begin|start|carry on|go "
                         r"ahead|do (it|this|that)))?(\? (i'll|it'll|it will|i will|this will|this won't|it won't|it shouldn't|it should) [^?]*)?\W*$"
                         r"|\bthat sound (ok|okay|alright|all right|fine|good)( with you| for you| by you| to you)?\?\W*$")
# "i'd like to have a look in your ears, okay?" (also "..., ok." and "... ears okay?" as transcribed)
OKAY_END = re.compile(r"(,? (ok|okay|alright|all right|yeah)(,? (buddy|mate|love|sweetheart|darling|kiddo|champ))? ?\?( (it|this|that) (doesn't|won't|will not|shouldn't) [^?]*)?|, (ok|okay|alright|all right)\.?)$")
EXAM_PLAN = re.compile(r"\b(let me|let's|i'm going to|i'm gonna|i'll|i (do )?want to|i'd like to|i just want to|i wanna|i'm just going "
                        r"to|i'm just gonna)( just| quickly| now| gently| carefully| go ahead and| go ahead,)* ((tell )?dax( a little( bit)?)? about you|examine|have a (quick |little )?(look|"
                        r"feel|listen|peek)|(push|pinch|tap|bend|lift|move|test) (against |on )?(your|his|her|the skin)|give (you )?(the|your|an|a) (injection|jab|vaccine)|take (some |a little )?blood|take a (quick )?(look|listen)|feel|listen|press|(pop|put|place|wrap|slip) (this|these|it|(this|the|a) (little |small )?[\w-]+) (on|onto|around|under|in|over) (your|his|her)|take (the|this|your|his|her) [\w-]+ off|shine a (light|torch)|clean (this|that|the|your|it)|swab (your|the|his|her)|numb (this|that|the|your|it)|check (out )?(his|her)|check (out )?your|be (listening|checking|examining|feeling|pressing)|"
                        r"do (a|my|your) (quick )?(physical )?"
                        r"(exam|physical|examination))\b"
                        # "i'll just have a look over your blood results, okay?" reviews results: nothing is done to the patient
                        r"(?! (at|over|through) (some of |all of |a few of )?(your|the|these|those|his|her) (vital|vitals|labs?|results?|"
                        r"x-?rays?|scans?|bloods?|blood (work|tests?)|chart|notes|records?|images?|echo|ecg|ekg|mri|ct|numbers|readings)\b)")
# permission asked in forms the narrow patterns above miss: "ok if i take a look?", "you don't mind me
# having a look?", "would you like me to call your son?", "would you let me press on it?"
ASK_PERM = re.compile(
    r"(^(?:(?:so|and|right|just|um|now)[,]?\s+)*(ok|okay|alright|all right)( with you)? (if (i|we|my|the|one)\b|to) |"
    r"\b(you|you're|you are|are you)( be)? (alright|all right|ok|okay) (if|for me to|with me)\b|"
    r"\b((do|would|will) )?you (don't )?mind (me|my|us|him|her|them|if|one of|the \w+ (examining|doing|taking|sitting|"
    r"joining|watching|staying))\b(?! asking\b(?! (the|a|my|one of|our) \w+ to\b))|^(?:(?:so|and|right|just|um|okay|ok)[,]?\s+)*mind if (i|we)\b|"
    r"\bwould you agree to\b|\b(am i|are we) (ok|okay|alright|all right|fine) to\b|"
    # "if you don't mind i'd like to check your reflexes" heading a long turn of findings: its main act is the ask
    r"\b(if (it's|that's|it is) (ok|okay|alright|all right) with you|if you don't mind),? (i|we)('d| would) like to\b|"
    # a bare "would you like that?" after an offer
    r"^(?:(?:okay|ok|so|and|well)[,.]?\s+)*would you like that\W*\?\W*$|"
    # "should we start?", "shall we get started?": agreement to begin what is done with the patient
    r"^(?:(?:so|and|right|okay|ok|alright|well)[,]?\s+)*(shall|should) we (just )?(start|begin|get started|make a start)\W*\?$|"
    r"\b(would you|you'd) (be open to|be up for|be keen (on|to (try|give|have|start))|be interested in (trying|having|starting|giving|getting|being|seeing|"
    r"speaking|joining|a|an|the|some)|want to (try|go ahead|do|have|get|start))\b|\bdo you want to (go ahead|try|get|have|start)\b|"
    r"\bis that something you('d| would) (want|like|agree to|be (ok|okay|happy|comfortable|alright|all right) with)\b|\bwould that work for you\b|\bif you('d)? (want|like)( it| to)?[,]? "
    r"(i|we) (can|could)\b(?! (talk|discuss|chat|go over|speak|come back to|print|grab you|get you (a|some)|make you|write (it|that|them|this) down|(send|give) you (a|the|some) (link|leaflet|information|info|number)))|"
    r"\b((i|we) can|i'm happy to|i'd be happy to|we're happy to) (?!(talk|discuss|chat|speak|print)\b)\w+ "
    r".{0,50}\bif you('d)? (want|like)( it| that)?\b|\bwould you prefer (a|an|that|"
    r"me|us|to have|someone)\b|\bwould you like (someone|anyone|somebody) (else )?(present|here|with you|in the room)\b|"
    r"\b(are|would) you (be )?(still )?(good|okay|ok|alright) (with|for) (me|us|a|an|the|my|our)\b|"
    r"(?<!what )\b(would you like|do you want|would you prefer|shall i|should i) (me|us|them|him|her|someone|somebody|the nurse|the students?) to\b(?! (go over|explain|repeat|say|run "
    r"through|write (it|that|them) down)\b)|"
    r"\bshall (i|we) (just )?(go ahead|proceed|ask (the|your|a|one|someone)|get (the|a|an|your|that|this|those|these|some)|ring|call|contact|book|refer|examine|have a|take|do (the|a|an|it)|start you|"
    r"get you|put|give|send|arrange|pop|check your|listen|look at|try)\b|"
    r"\bwould you like (a|an|your|someone|anyone|somebody) (\w+ )?(chaperone|nurse|relative|to stay|to be|in the room|with you)|"
    r"(?<!always offer a )(?<!we offer a )(?<!normally offer a )(?<!as a )(?<!as the )(?<!you )(?<!to )\bchaperone\b(?! (present|offered|was|is|will be)\b)|\bwould you like one\b|"
    r"\b(would|will) you (let|allow) (me|us)\b|\bwould you consider\b|how would you feel about\b|"
    r"\b(are|would|will|do) you (be |feel )?(happy|comfortable|willing|agreeable|content) (for (me|us|him|her|them|the|your|"
    r"one|a|an|my|our)|to,? (actually |just |maybe |really )?,? ?(sign|go|have|be|let|start|try|proceed|continue|carry|take|"
    r"come|do|send|give|get|use|stay|see|speak|talk))\b|"
    r"(?<!said )(?<!said that )\byou('re| are) (happy|comfortable|okay|ok|alright) (for|with) (me|us)\b|"
    r"\b(is it|is that|would it be|it's) (ok|okay|alright|all right|fine) (with you( both| two| all)? )?if (the|a|an|my|our|he|she|they|one|"
    r"your|i|we|(dr|doctor|nurse) [a-z]+|[a-z]+ (has|does|takes|comes|sits|joins|stays|watches|examines|listens|looks|checks))\b|"
    r"(?<!(?<!thank) you )\b(can|could|may) (i|we)( just| quickly| also| please)* (turn on|switch on|use|give (it|you)|do (a|an|the|some)|"
    r"have a (gentle |quick |little )?(feel|look|listen|go)|numb|clean|draw|send|ring|contact|involve|bring (in )?(a|the|my|one)|"
    r"photograph|let (a|the|my|one)|have (a|the) (student|trainee|nurse|colleague))\b|"
    r"(?<!what )(?<!how )(?<!where )(?<!when )(?<!who )(?<!which )(?<!why )"
    r"(?<!(?<!thank) you )\b(can|could|may) (i|we)( just| possibly| quickly| also| please)* (?!(just|possibly|quickly|also|please|double|ask|get|have your|confirm|check your (name|date|"
    r"address|details|number)|check (that|this|it) with you|help|say|talk|go back|clarify|tell|explain|see (what|if|how)|make sure|recap|summari[sz]e|"
    r"call you|speak to you|start (by|with)|come back|move on|just check (that|what|when|whether|if)|take (your|a) (history|"
    r"name|details)|be|do anything|offer|go through|run through|begin|start off|double check|just double|drive|drink|"
    r"eat|go on|go back|exercise|swim|fly|work|shower|still|come off|stop taking|take (it|them|these|this)|have (a|some) "
    r"(drink|bath|shower)|travel)\b)[a-z]+|"
    r"^(?:(?:so|and|right|just|um|okay|ok|then)[,]?\s+)*(happy|okay|ok|alright|comfortable) for (me|us)\b|"
    r"^(?:(?:so|and|right|okay|ok|um|yes|please)[,]?\s+)*(may|can) i,?( please)?\W*\?\W*$|\byou agree( with (this|that|it))?\W*\?\W*$|\bno problem for you\W*\?|"
    r"\b(would you|will you|if you'd|if you would) (permit|allow|let) (me|us)\b|\b(you|you'd) (might |would )?be (happy|comfortable|okay|ok) (with|for) (me|us)\b|"
    r"\b(is it|is that) (ok|okay|alright|all right|fine) (i|we) (take|do|have|check|examine|look|pop|put|give|listen)\b|"
    r"^(?:(?:so|and|right|okay|ok|just|now)[,]?\s+)*(a )?quick (look|listen|feel|check|peek) (in|at|of|to|on)\b.*\b(yeah|okay|ok|alright)\W*\?\W*$|"
    r"\b(are|would|will) you (be )?(okay|ok|alright|comfortable) (with|being|doing|switching|having|for (your|the|him|her))\b|"
    r"\bwould you like (to (have|try|start|go ahead|be (referred|put on|added to|seen|booked|started)|see|speak|get)|a (referral|prescription))\b|"
    r"\bhow do you feel about (that|this|trying|starting|going|having|being|us|me)\b|would that be something you|"
    r"\bwith your (okay|ok|say-so|blessing)\b|\b(student|trainee|registrar|observer)s?\b.*\b(is that|would that be) "
    r"(ok|okay|alright|all right|fine)|\brecord(ed|ing|s)?\b.*\b(is that|would that be|are you) (ok|okay|alright|all right|"
    r"fine|happy|comfortable)\b)")
TAIL_OK2 = re.compile(r"\b(if (that's|that is|it's|it is|thats) (ok|okay|alright|all right|fine)( with you| by you| for you)?|"
                       r"if you('re| are)? (ok|okay|happy|comfortable|alright|fine|agreeable)( with (that|it|this))?(?! to\b(?!\W*$))(?!,? you (can|could|may|might)\b)|if you're up for (that|it|this)|if you (don't|do not) object|if you have no objections?|"
                       r"if you agree|if that works for you|if you('re| are) open to (that|it|this|the idea|trying)|if (this|that|it) sounds (good|ok|okay|alright|all right)( to you)?|if you're in agreement|if you are in agreement|if you don't mind(?! (me )?(asking|saying|telling|sharing))(?!,? (it's|it is|it was|that's|that is|there's|there is|you've|you have|you're|you are|you were)\b)|"
                       r"with your (permission|consent|agreement))\b|,? (would|do) you mind\W*$|\bif you('d| would) rather\W*$|,? or would you rather (not|i didn't|we didn't)\W*\??\W*$|"
                       r"^(?:(?:so|and|okay|ok|well)[,]?\s+)*if you('d| would) rather,? (i|we) (can|could)\b|"
                       # "..., is that alright with you", "..., how does that sound to you?", "..., would you like that?"
                       r"\bis (that|this) (ok|okay|alright|all right|fine) with you\W*$|,? how does (that|this) sound( to you)?\W*\?\W*$|"
                       r",? would you like that\W*\?\W*$|,? does (that|this) sound (ok|okay|alright|all right|fine|good|reasonable)( to you| for you| with you)?\W*\?\W*$|"
                       # "..., or does that sound like a fair plan?" at the end of a proposal
                       r"\bdoes (that|this) sound like (a|an) (good|ok|okay|reasonable|fair|decent) plan( to you| for you| with you)?\W*\?\W*$|"
                       # said on its own after a proposal: "is that ok with you?", "would that be alright?", a bare "is that ok?"
                       # (two blind labellers read 8 of 10 bare ones on the dev splits as asking agreement)
                       r"^(?:(?:okay|ok|so|and|right|um|alright)[,.]?\s+)*((is|would) that be|is that) (ok|okay|alright|all right|fine)"
                       r"(( with you| by you| for you)(,? \w+)?\W*$|\s*\?\W*$)|"
                       r"^(?:(?:okay|ok|so|and|right|alright|now|well|yeah|yes)[,.]?\s+)*does that sound( like)? (ok|okay|alright|all right|fine|"
                       r"good|a good plan)( with you| to you| for you)?(,? [a-z]+)?\W*$|"
                       r"^(?:(?:okay|ok|so|and|right|alright|now|well)[,.]?\s+)*(that )?sounds?( like)? (ok|okay|alright|all right|fine|good|"
                       r"a good plan|a plan)( with you| to you| for you)?\?\W*$|"
                       r"^(?:(?:okay|ok|so|and|right|alright|now|well|yeah)[,.]?\s+)*how does (that|this) sound( to you)?\?\W*$|^(?:(?:okay|ok|so|and|right|um)[,.]?\s+)*would that be (ok|okay|"
                       r"alright|all right|fine)(,? \w+)?\W*$")
GRANT2 = re.compile(r"^" + BARE_GO + LEAD + r"(?:(yes|yeah|yep|sure|of course|no problem|absolutely|certainly|fine|go on)[,.!]?\s+"
                     r"(that's (absolutely |totally |perfectly )?(fine|ok|okay|alright)[,.]?\s*)?(you can(?! (sit|stand|get|lie|pop|put) (up|down|back|dressed|your)\b)|go ahead|go on|"
                     r"go for it|do it|carry on|press away|i'm (happy|ok|okay|fine|alright) (for|with|to)|"
                     r"i don't mind|i give|the \w+ can)|go for it|i give (my |you my )?(permission|consent)|"
                     # "of course, examine whatever you need to", "yep, happy for you to send it", "fine by me"
                     r"(?:(yes|yeah|yep|sure|of course|absolutely|certainly|no problem|fine|no|that's fine|that's okay|"
                     r"that's ok|that's alright)[,.!]?\s+)+(that's (fine|okay|ok)[,.]?\s+)?(feel free to|(i'm )?happy for (you|him|"
                     r"her|them|the \w+) to|you can (send|share|record|film|photograph|have a look|look)|i don't mind (the|a|an|you|him|"
                     r"her|them|my|it|that|students?)\b|(examine|record|film|share|send|photograph) (it|this|that|whatever|away|"
                     r"them|me)\b)|^(fine|okay|ok) by me\b|(that's|that is) (fine|ok|okay|alright) (by|with) me\W*$|"
                     r"you're (more than |very |most )?welcome to (record|video|film|photograph|take a (photo|picture|video)|bring|have (someone|your))\b|"
                     r"i don't mind( at all)?[,.]? (go|you)|i'm (happy|okay|ok|fine) (for you|with you|for him|for her|to have)|"
                     r"(of course|course|yes|yeah|sure)[,]? (doctor|doc|nurse)?[,]? ?(go ahead|you can(?! (sit|stand|get|lie|pop|put) (up|down|back|dressed|your)\b))|"
                     r"(yes|yeah|sure|of course)[,]? (he|she|they) can (have|get|do|go ahead)\b|"
                     r"(that's|it's) (fine|okay|ok|alright)[,]? (the|my) \w+ can|(that's|it's) (absolutely|totally|perfectly|completely) (fine|okay|ok|alright)[,.]? "
                     r"(go ahead|go for it|carry on|feel free)|(yes|yeah|sure)[,]? you can \w+ (me|my|it|her|him|them)\b|"
    r"((yes|yeah|sure|ok|okay|mm|no|alright)[,]? )+(that's |it's )?((absolutely|totally|perfectly) )?(fine|okay|ok|alright)?[,]? ?"
    r"you can (examine|have|talk|share|do|go|leave|look|take|call|record|use|press|move|stay|check|speak|tell|send|refer)\b|"
    r"((yes|yeah|sure|ok|okay|no|of course|no problem|sure thing|absolutely|certainly)[,]? )+((that's|it's) ((absolutely|totally|perfectly|completely) )?(fine|okay|ok|alright)[,]? )?"
    r"(he|she|they|(your|the|my) (husband|wife|partner|mum|mom|mother|dad|father|son|daughter|friend|carer|sister|brother|"
    r"nurse|colleague|student)) can (absolutely |certainly |definitely |of course |still )?(stay|come in|come with|be in|be here|"
    r"be present|sit in|join|watch|remain)\b|"
    r"((yes|yeah|sure|ok|okay|no)[,]? )+(that's|it's) ((absolutely|totally|perfectly) )?(fine|okay|ok|alright)"
    r" with me( \w+)?[.!]?$)")
